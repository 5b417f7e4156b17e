#pragma once
// Camera calibration from views of a planar board: Zhang's closed-form initialisation (OpenCV's
// calibrateCamera), then a Ceres bundle refinement of the intrinsics, the five distortion coefficients
// and every view's pose, with the parameters' standard deviations from the solver's covariance.
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>

#include <opencv2/core/types.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace humanpt::calib {

/// One image's detected board: its feature points in the board frame (mm) and in the image (px).
struct ViewObservation {
  std::string name;
  std::vector<cv::Point3f> object_mm;
  std::vector<cv::Point2f> image_px;
  std::string problem;  ///< why the image gave no points (unreadable, board not found); the rejection reason
};

/// Reads each image (grey) and finds the board: one observation per file, in order; an unreadable image, one
/// of another size than the first readable one, or one without the board has no points and its `problem`.
/// `size` is the first readable image's size (0 x 0 when none).
std::vector<ViewObservation> detect_in_images(const std::vector<std::string>& files, const BoardSpec& board,
                                              cv::Size& size);

struct CalibrationOptions {
  int min_views = 4;               ///< fewer usable views: TooFewViews
  double reject_rms_factor = 3.0;  ///< a view is rejected when its RMS exceeds factor x the median ...
  double reject_rms_min_px = 0.5;  ///< ... and this floor,
  /// A point further from the model than factor x the robust SD of every used point's residual (1.4826 x the
  /// median absolute coordinate) and this floor is left out (a misfound corner: a few points pixels off,
  /// which the view's RMS over all its points may not show); a view with more than max(2, 10 %) of its
  /// points that far is rejected (a misfound board).
  double reject_point_factor = 6.0;
  double reject_point_min_px = 1.0;
};

/// Names of the refined parameters, in CalibrationResult::sd order.
inline const std::array<const char*, 9> kParameterNames{"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};

struct ViewResult {
  std::string name;
  bool used = false;
  std::string reason;        ///< why rejected
  std::vector<int> left_out; ///< points (indices into the view's points) left out as outliers
  double rms_px = 0;         ///< with the final model (also for rejected views, when they have a pose)
  cv::Vec3d rvec, tvec_mm;   ///< board pose cTb (Rodrigues, mm)
};

struct CornerResidual {
  int view = 0, point = 0;
  cv::Point2f observed_px;
  cv::Point2f residual_px;  ///< observed - projected
};

struct CalibrationResult {
  CameraModel camera;
  std::array<double, 9> sd{};          ///< standard deviation of fx fy cx cy k1 k2 p1 p2 k3 (px, unitless)
  /// Their covariance, row-major 9 x 9 in the same order (sd = the square roots of its diagonal); all zero when
  /// the solver could not compute it.
  std::array<double, 81> covariance{};
  double rms_px = 0;                   ///< over the used views' points
  double sigma_px = 0;                 ///< residual standard deviation per coordinate (dof-corrected)
  std::vector<ViewResult> views;       ///< in input order
  std::vector<CornerResidual> residuals;  ///< every used point's residual
  int used_views() const;
};

/// Too few usable views: what() says how many and which poses would help.
class TooFewViews : public std::runtime_error {
 public:
  TooFewViews(const std::string& what, int usable) : std::runtime_error(what), usable(usable) {}
  int usable;
};

/// Calibrates from the views (views with fewer than 6 points are rejected with the reason). Views whose RMS
/// is an outlier are rejected, points far from the model left out (CalibrationOptions), and the calibration
/// redone without them (three rounds at most).
/// @throws TooFewViews when fewer than options.min_views remain; std::invalid_argument for mismatched sizes.
CalibrationResult calibrate_camera(const std::vector<ViewObservation>& views, cv::Size image_size,
                                   const CalibrationOptions& options = {});

/// Two calibrations from disjoint halves of the used views (alternate views) and how far apart they put the
/// image: max / median projection difference over the image, px.
struct CrossValidation {
  bool done = false;
  std::string reason;  ///< why not done
  CameraModel a, b;
  int views_a = 0, views_b = 0;
  double max_difference_px = 0, median_difference_px = 0;
  /// The same after the best-fitting rotation between the two camera frames (mrcal's comparison).
  double max_difference_rotated_px = 0, median_difference_rotated_px = 0;
};
CrossValidation cross_validate(const std::vector<ViewObservation>& views, const CalibrationResult& full,
                               cv::Size image_size, const CalibrationOptions& options = {});

/// What to capture next, from the used views' coverage of the image and their tilts (for TooFewViews and
/// the report).
std::string pose_advice(const std::vector<ViewObservation>& views, cv::Size image_size);

}  // namespace humanpt::calib
