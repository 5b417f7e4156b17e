#pragma once
// The two virtual cameras of a PSVS from board views taken with one light path covered, then the other (the
// n-th right and left views show the board in the same place): each camera calibrated on its own (zhang.hpp),
// then their relative pose, initialised from the per-view board poses and refined with Ceres over both
// images' points, with its standard deviations. And the paper's mirror alignment check from that pose.
//
// Convention (OpenCV's stereo sample, camera 1 = right virtual camera, camera 2 = left): X_left = R X_right + T,
// mm. For the PSVS model of PSVS_MODEL.md (parallel axes) R = I and T = O1 - O2 = (b + m, 0, -l).
#include <humanpt/camera_calibration/zhang.hpp>

#include <opencv2/core/matx.hpp>

namespace humanpt::calib {

/// The PSVS's own model of the pair: one real lens for both views (OpenCV's k1 k2 p1 p2 k3 on the complex
/// image about the real camera's centre u0, v0, normalised by the right view's fx, fy, as PsvsModel applies
/// it), each view's own fx fy cx cy, and the relative pose. Refined jointly after the per-view models.
struct PsvsLensFit {
  bool fitted = false;
  CameraModel right, left;    ///< intrinsics (their dist unused: the lens is `dist`)
  std::array<double, 5> dist{};
  double u0 = 0, v0 = 0;       ///< the lens centre (fixed: the midpoint of the two views' centres)
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T_mm;
  double rms_px = 0;
  /// Covariance of the fit's parameters, scaled by its residual variance (row-major 19 x 19; empty when the
  /// solver could not give it), in this order: the right view's fx fy cx cy, the left view's fx fy cx cy,
  /// k1 k2 p1 p2 k3, R's rotation vector (rad), T (mm). psvs_uncertainty.hpp says what it means for the TOB.
  std::vector<double> covariance;
  static constexpr int kParams = 19;
};

struct StereoResult {
  CalibrationResult right, left;
  PsvsLensFit psvs;  ///< the pair in the PSVS's one-lens model: what psvs.yaml holds
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d T_mm;
  std::array<double, 6> sd{};  ///< SD of the rotation vector (deg, about x y z) and of T (mm)
  double rms_px = 0;           ///< over both images of the pairs used
  int pairs = 0;               ///< pairs with the board found and used in both views
};

/// @throws TooFewViews when either camera has too few usable views or fewer than 3 pairs remain;
///         std::invalid_argument when the lists differ in length.
StereoResult calibrate_stereo(const std::vector<ViewObservation>& right, const std::vector<ViewObservation>& left,
                              cv::Size image_size, const CalibrationOptions& options = {});

/// The rotation vector (rad) of R, exact for small rotations. cv::Rodrigues returns zero for rotations below
/// 1e-5 rad (0.00057 deg); between two virtual cameras that is 0.014 px in the left view at au 1400, which shifts
/// the TOB's depth at 600 mm by about 0.03 mm, as much as the blob noise costs.
cv::Vec3d rotation_vector(const cv::Matx33d& R);

/// The mirror alignment check: the rotation between the virtual cameras, and the vertical disparity it (and
/// T's y component) causes for points at the working distance over the right image.
struct MirrorCheck {
  double rx_deg = 0, ry_deg = 0, rz_deg = 0;  ///< rotation vector of R, deg
  double vertical_disparity_px = 0;           ///< largest |(vL - v0L) - (vR - v0R)| at the working distance
  double working_distance_mm = 0;
  double tolerance_px = 0;
  bool parallel_model_holds = false;          ///< vertical disparity within the tolerance
};
MirrorCheck check_mirrors(const CameraModel& right, const CameraModel& left, const cv::Matx33d& R,
                          const cv::Vec3d& T_mm, double working_distance_mm, double row_tolerance_px);

}  // namespace humanpt::calib
