#pragma once
// Camera files and the calibration report. Every writer writes to a temporary name in the same folder,
// checks the write and the close, then renames onto `path`; on failure it throws std::runtime_error naming
// the file and nothing is left under `path`.
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <opencv2/core/persistence.hpp>

#include <string>

namespace humanpt::calib {

/// Writes `text` to `path` atomically (temporary + rename). @throws std::runtime_error naming the file.
void write_file_atomic(const std::string& path, const std::string& text);

/// The keys of the intrinsics' uncertainty in camera.yaml, in calib::kParameterNames' order: the standard
/// deviations (1 x 9) and the covariance (9 x 9; px^2 for fx fy cx cy, unitless for the distortion).
inline constexpr const char* kStdDevKey = "std_dev_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3";
inline constexpr const char* kCovarianceKey = "covariance_intrinsics_fx_fy_cx_cy_k1_k2_p1_p2_k3";

/// OpenCV's calibration sample layout (cv::FileStorage YAML): calibration_time, nr_of_frames, image_width,
/// image_height, board_width, board_height, square_size, flags, camera_matrix, distortion_coefficients
/// (1 x 5), avg_reprojection_error, per_view_reprojection_errors, extrinsic_parameters (rvec, tvec per used
/// view), and the extra keys kStdDevKey, kCovarianceKey and view_names (ignored by OpenCV's readers).
/// @throws std::runtime_error naming the file.
void write_opencv_camera(const std::string& path, const CalibrationResult& r, const BoardSpec& board);
/// Opens an OpenCV FileStorage YAML file for reading. @throws std::runtime_error "<path>: no such file",
/// "cannot open", "not an OpenCV YAML/XML file (<reason>)" (OpenCV's parser throws cv::Exception and, on some
/// hostile files, std::length_error or std::bad_alloc), or for a NUL byte or an XML file: OpenCV 4.6's XML
/// parser faults (SIGSEGV) on malformed ones, so they are refused before it runs (all found by fuzz_files).
cv::FileStorage open_file_storage(const std::string& path);

/// Reads `key` of an open FileStorage as an integer (0 when absent). @throws std::runtime_error
/// "<path>: <key>: cannot read (...)" where OpenCV asserts or its parser throws.
int read_int(const cv::FileStorage& fs, const std::string& path, const char* key);

/// Reads `key` of an open FileStorage as a matrix (empty when the key is absent), after checking what the file
/// states: a `!!opencv-matrix` map of integer rows and cols, at most `max_values` values, and as many data
/// values as they say. OpenCV would otherwise allocate what a hostile file states (48 GB for a mistyped
/// `cols`, found by fuzz_files) or assert. @throws std::runtime_error "<path>: <key>: ..." naming what is wrong.
cv::Mat read_small_matrix(const cv::FileStorage& fs, const std::string& path, const char* key, int max_values);

/// Reads camera_matrix, distortion_coefficients, image_width, image_height back.
/// @throws std::runtime_error naming the file and the missing or malformed key.
CameraModel read_opencv_camera(const std::string& path);

/// ViSP's two models of this camera. ViSP's perspectiveProjWithDistortion has one radial coefficient each
/// way (kud: undistorted -> distorted, kdu: back), so it approximates the five-coefficient model; the fits
/// are least squares over the image and their largest errors are reported.
struct VispModels {
  double px = 0, py = 0, u0 = 0, v0 = 0;              ///< perspectiveProjWithoutDistortion (best pinhole)
  double max_error_without_px = 0;
  double pxd = 0, pyd = 0, u0d = 0, v0d = 0, kud = 0, kdu = 0;  ///< perspectiveProjWithDistortion
  double max_error_kud_px = 0, max_error_kdu_px = 0;
};
VispModels fit_visp_models(const CameraModel& c);
/// vpXmlParserCamera's format: camera `name`, image size, both models. @throws std::runtime_error.
void write_visp_camera(const std::string& path, const CameraModel& c, const VispModels& m,
                       const std::string& name = "Camera");

/// The human-readable report: every image (used / rejected and why), per-view RMS, every parameter with its
/// standard deviation, the projection uncertainty (naming `uncertainty_png`, the plot of it written beside),
/// the worst corners, the cross-validation, the ViSP fit errors.
std::string calibration_report(const CalibrationResult& r, const CrossValidation& xv, const VispModels& visp,
                               const BoardSpec& board, const std::vector<std::string>& unread,
                               const std::string& uncertainty_png = "uncertainty.png");

}  // namespace humanpt::calib
