#pragma once
// The project's camera model: a pinhole (fx, fy, cx, cy in px, no skew) with OpenCV's lens distortion
// (k1 k2 p1 p2 k3, in OpenCV's order). Pixel centres at integer coordinates.
#include <opencv2/core/types.hpp>

#include <array>
#include <optional>
#include <vector>

namespace humanpt::calib {

struct CameraModel {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> dist{0, 0, 0, 0, 0};  ///< k1 k2 p1 p2 k3

  /// Measured (distorted) pixel of a normalised ray (x / z, y / z).
  cv::Point2d project_normalised(double x, double y) const;
  /// Normalised ray of a measured pixel (iterative inverse of the lens, to 1e-12).
  cv::Point2d unproject(const cv::Point2d& px) const;
  /// The same where that ray is the camera's: nothing where the lens polynomial folds back. A lens fitted
  /// where the boards were can turn beyond them (large k2 and k3 of opposite signs, as on a set of few views):
  /// there a pixel has two rays or none and unproject's answer means nothing. A ray is taken when the
  /// round trip holds (1e-6 px) and the lens maps the segment from the optical axis to it one-to-one (the
  /// distortion's Jacobian keeps a positive determinant along it).
  std::optional<cv::Point2d> unproject_valid(const cv::Point2d& px) const;
};

/// Largest distance, px, between where `a` and `b` put the same ray, over a grid of pixels of a's image
/// (every `step_px`): each pixel unprojected with `a`, projected with `b`; pixels where `a`'s lens folds
/// back (CameraModel::unproject_valid) are left out. Also the median via `median_px`.
/// With `fit_rotation`, the rays are first turned by the small rotation that best aligns b's projections with
/// a's (least squares over the grid, as mrcal does): what is left is the disagreement of the intrinsics alone,
/// not the arbitrary orientation of each calibration's camera frame.
double max_projection_difference_px(const CameraModel& a, const CameraModel& b, double step_px = 8.0,
                                    double* median_px = nullptr, bool fit_rotation = false);

/// How far the model's projection of a fixed ray may be off, from the covariance of its parameters (9 x 9,
/// row-major, fx fy cx cy k1 k2 p1 p2 k3: CalibrationResult::covariance). For the ray of pixel `px`
/// (unprojected with `c`), the 2 x 2 covariance of its projection, px^2 (row-major: uu uv vu vv), to first
/// order: J C J^T with J the projection's derivatives by the nine parameters (the model is linear in each).
/// Its trace is the expected squared distance between where the model and the true camera put the ray: the
/// quantity max_projection_difference_px measures against a known truth.
std::array<double, 4> projection_covariance(const CameraModel& c, const std::array<double, 81>& covariance, const cv::Point2d& px);

/// projection_covariance over a grid of the image (every `step_px`) as an RMS distance, px: sqrt of the trace.
/// Pixels where the lens folds back (CameraModel::unproject_valid) have no value (NaN in grid_px) and are
/// counted in `folded_fraction`; the median and the largest are over the others.
struct ProjectionUncertainty {
  double median_px = 0, max_px = 0;
  cv::Point2d worst_px;           ///< where max_px is
  double folded_fraction = 0;     ///< of the grid's pixels, where the model has no valid ray
  std::vector<double> grid_px;    ///< row-major over the grid (cols x rows), for the plot
  int cols = 0, rows = 0;
  double step_px = 0;
};
ProjectionUncertainty projection_uncertainty(const CameraModel& c, const std::array<double, 81>& covariance,
                                             double step_px = 8.0);

}  // namespace humanpt::calib
