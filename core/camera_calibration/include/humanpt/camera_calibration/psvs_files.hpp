#pragma once
// Files of a PSVS calibration (calibrate-psvs): DIR/psvs.yaml holding a `psvs:` section that run and detect
// accept as it is (PsvsParams::from_config), and OpenCV's stereo sample files intrinsics.yml (M1 D1 M2 D2)
// and extrinsics.yml (R T, and stereoRectify's R1 R2 P1 P2 Q). Camera 1 = the right virtual camera.
// All written to a temporary name and renamed; @throws std::runtime_error naming the file.
#include <humanpt/camera_calibration/stereo.hpp>

#include <string>

namespace humanpt::calib {

/// The beam splitter the user states (eq. 5-6 inputs); the calibration measures b + m and l.
struct SplitterSpec {
  double thickness_mm = 1.0;
  double refraction_index = 1.5;
  double omega1_deg = 45.0;
};

/// The `psvs:` section text with comments: measured (b + m, l, vertical offset, rotation) beside what eq.
/// 5-6 predict from the splitter; b = (b + m) - m(eq. 5).
std::string psvs_yaml(const StereoResult& s, const SplitterSpec& splitter, const MirrorCheck& check);
void write_opencv_stereo(const std::string& intrinsics_path, const std::string& extrinsics_path, const StereoResult& s);
/// Reads M1 D1 M2 D2 and R T back (image size from intrinsics.yml's image_width / image_height).
/// @throws std::runtime_error naming the file and key.
StereoResult read_opencv_stereo(const std::string& intrinsics_path, const std::string& extrinsics_path);

}  // namespace humanpt::calib
