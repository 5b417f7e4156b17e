// The pinhole + OpenCV distortion model and the comparison of two models over the image.
#include <humanpt/camera_calibration/camera_model.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace humanpt::calib {
namespace {
Eigen::Vector2d distort_normalised(const std::array<double, 5>& k, double x, double y) {
  const double r2 = x * x + y * y;
  const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  return {x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x), y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y};
}
}  // namespace

cv::Point2d CameraModel::project_normalised(double x, double y) const {
  const Eigen::Vector2d d = distort_normalised(dist, x, y);
  return {cx + fx * d.x(), cy + fy * d.y()};
}

cv::Point2d CameraModel::unproject(const cv::Point2d& px) const {
  const Eigen::Vector2d target((px.x - cx) / fx, (px.y - cy) / fy);
  Eigen::Vector2d x = target;
  // Newton on the distortion; the Jacobian by central differences (the function is a low-order polynomial).
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d r = distort_normalised(dist, x.x(), x.y()) - target;
    if (r.norm() < 1e-14) break;
    const double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distort_normalised(dist, x.x() + h, x.y()) - distort_normalised(dist, x.x() - h, x.y())) / (2 * h);
    J.col(1) = (distort_normalised(dist, x.x(), x.y() + h) - distort_normalised(dist, x.x(), x.y() - h)) / (2 * h);
    x -= J.partialPivLu().solve(r);
  }
  return {x.x(), x.y()};
}

double max_projection_difference_px(const CameraModel& a, const CameraModel& b, double step_px, double* median_px) {
  std::vector<double> d;
  for (double v = 0; v <= a.height - 1 + 1e-9; v += step_px)
    for (double u = 0; u <= a.width - 1 + 1e-9; u += step_px) {
      const cv::Point2d ray = a.unproject({u, v});
      const cv::Point2d q = b.project_normalised(ray.x, ray.y);
      d.push_back(std::hypot(q.x - u, q.y - v));
    }
  if (d.empty()) return 0;
  if (median_px) {
    std::vector<double> c = d;
    std::nth_element(c.begin(), c.begin() + long(c.size() / 2), c.end());
    *median_px = c[c.size() / 2];
  }
  return *std::max_element(d.begin(), d.end());
}

}  // namespace humanpt::calib
