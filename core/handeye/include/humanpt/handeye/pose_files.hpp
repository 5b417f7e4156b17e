#pragma once
// The robot-pose and camera files of the hand-eye calibration.
//  - ViSP's vpPoseVector YAML (what ViSP's hand-eye acquisition tools write as pose_fPe_N.yaml and what
//    they read as eMc.yaml): `rows: 6`, `cols: 1`, `data:` tx ty tz in metres, then the theta-u rotation
//    vector in radians, each as a one-element list (`- [0.1]`) or all six in one flat list.
//  - The project's CSV: a header naming `image,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg` (any column order,
//    other columns refused), one row per station; R = Rz(yaw) Ry(pitch) Rx(roll) (geometry.hpp).
// Every pose read is the flange F in the robot base B: bTf (^B T_F), translation in mm.
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/handeye/intrinsics.hpp>

#include <string>
#include <vector>

namespace humanpt::handeye {

/// Reads one vpPoseVector YAML file. @throws InputError "<path>:<line>: <key>: expected ..., got ..." for a
/// missing, unknown or malformed key (rows, cols, data), a non-finite or out-of-range number (|t| at most
/// 1000 m, each theta-u component at most 10 rad), or an unreadable file.
Pose read_visp_pose(const std::string& path);

/// The vpPoseVector YAML text of a pose (translation converted to metres), as vpPoseVector::saveYAML writes it.
std::string visp_pose_yaml(const Pose& pose);

/// One row of the project's pose CSV.
struct CsvPose {
  std::string image;  ///< as written in the CSV (relative names are relative to the CSV's folder; see image_path)
  std::string image_path;  ///< resolved against the CSV's folder
  Pose bTf;
  int line = 0;
};
/// Reads the CSV. @throws InputError "<path>:<line>: <column>: expected ..." (missing or unknown column,
/// wrong field count, a bad number); an empty file or one without rows is refused.
std::vector<CsvPose> read_pose_csv(const std::string& path);

/// Reads the camera: an OpenCV FileStorage camera.yaml (camera_calibration's reader) or, for a name ending
/// in .xml, ViSP's vpXmlParserCamera file (its first camera; perspectiveProjWithDistortion if present, where
/// ViSP's kud is OpenCV's k1 in this model, else the pinhole).
/// @throws InputError naming the file and what is missing.
calib::CameraModel read_camera(const std::string& path);

/// The uncertainty of that file's intrinsics: camera.yaml's covariance (calib::kCovarianceKey, 9 x 9), or else
/// its SDs (calib::kStdDevKey, the diagonal); zero for a camera.xml or a yaml with neither key.
/// @throws InputError naming the file and the key when one is present but malformed (size, non-finite, a
///         negative variance, not symmetric).
IntrinsicsCovariance read_camera_covariance(const std::string& path);

}  // namespace humanpt::handeye
