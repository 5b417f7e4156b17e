// The pinhole + OpenCV distortion model and the comparison of two models over the image.
#include <humanpt/camera_calibration/camera_model.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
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

std::optional<cv::Point2d> CameraModel::unproject_valid(const cv::Point2d& px) const {
  const cv::Point2d r = unproject(px);
  if (!std::isfinite(r.x) || !std::isfinite(r.y)) return std::nullopt;
  const cv::Point2d back = project_normalised(r.x, r.y);
  if (!(std::hypot(back.x - px.x, back.y - px.y) < 1e-6)) return std::nullopt;
  // The lens's Jacobian along the segment from the axis: its determinant is 1 on the axis and must not reach 0.
  const int n = 16;
  for (int k = 1; k <= n; ++k) {
    const double t = double(k) / n, x = t * r.x, y = t * r.y, h = 1e-7 * std::max(1.0, std::hypot(x, y));
    const Eigen::Vector2d du = (distort_normalised(dist, x + h, y) - distort_normalised(dist, x - h, y)) / (2 * h);
    const Eigen::Vector2d dv = (distort_normalised(dist, x, y + h) - distort_normalised(dist, x, y - h)) / (2 * h);
    if (!(du.x() * dv.y() - du.y() * dv.x() > 0)) return std::nullopt;
  }
  return r;
}

double max_projection_difference_px(const CameraModel& a, const CameraModel& b, double step_px, double* median_px,
                                    bool fit_rotation) {
  std::vector<Eigen::Vector3d> rays;
  std::vector<Eigen::Vector2d> px;
  for (double v = 0; v <= a.height - 1 + 1e-9; v += step_px)
    for (double u = 0; u <= a.width - 1 + 1e-9; u += step_px) {
      const std::optional<cv::Point2d> r = a.unproject_valid({u, v});
      if (!r) continue;
      rays.emplace_back(r->x, r->y, 1.0);
      px.emplace_back(u, v);
    }
  if (rays.empty()) return 0;
  auto residuals = [&](const Eigen::Vector3d& w, Eigen::VectorXd& r) {
    const Eigen::Matrix3d R = w.norm() > 0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix()
                                           : Eigen::Matrix3d::Identity();
    r.resize(Eigen::Index(2 * rays.size()));
    for (size_t i = 0; i < rays.size(); ++i) {
      const Eigen::Vector3d q = R * rays[i];
      const cv::Point2d p = b.project_normalised(q.x() / q.z(), q.y() / q.z());
      r(Eigen::Index(2 * i)) = p.x - px[i].x();
      r(Eigen::Index(2 * i + 1)) = p.y - px[i].y();
    }
  };
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::VectorXd r;
  residuals(w, r);
  // Gauss-Newton on the three rotation parameters, numeric Jacobian (the rotation is tiny).
  for (int it = 0; fit_rotation && it < 10; ++it) {
    Eigen::MatrixXd J(r.size(), 3);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[k] = 1e-7;
      Eigen::VectorXd rp;
      residuals(w + d, rp);
      J.col(k) = (rp - r) / 1e-7;
    }
    const Eigen::Vector3d step = -(J.transpose() * J).ldlt().solve(J.transpose() * r);
    w += step;
    residuals(w, r);
    if (step.norm() < 1e-12) break;
  }
  std::vector<double> d(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) d[i] = std::hypot(r(Eigen::Index(2 * i)), r(Eigen::Index(2 * i + 1)));
  if (median_px) {
    std::vector<double> c = d;
    std::nth_element(c.begin(), c.begin() + long(c.size() / 2), c.end());
    *median_px = c[c.size() / 2];
  }
  return *std::max_element(d.begin(), d.end());
}

std::array<double, 4> projection_covariance(const CameraModel& c, const std::array<double, 81>& covariance, const cv::Point2d& px) {
  const cv::Point2d n = c.unproject(px);
  const double x = n.x, y = n.y, r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const Eigen::Vector2d d = distort_normalised(c.dist, x, y);
  // u = cx + fx d.x, v = cy + fy d.y; d is linear in k1 k2 p1 p2 k3 (OpenCV's model), so every derivative is exact.
  Eigen::Matrix<double, 2, 9> J;
  J << d.x(), 0, 1, 0, c.fx * x * r2, c.fx * x * r4, c.fx * 2 * x * y, c.fx * (r2 + 2 * x * x), c.fx * x * r6,
      0, d.y(), 0, 1, c.fy * y * r2, c.fy * y * r4, c.fy * (r2 + 2 * y * y), c.fy * 2 * x * y, c.fy * y * r6;
  const Eigen::Map<const Eigen::Matrix<double, 9, 9, Eigen::RowMajor>> C(covariance.data());
  const Eigen::Matrix2d S = J * C * J.transpose();
  return {S(0, 0), S(0, 1), S(1, 0), S(1, 1)};
}

ProjectionUncertainty projection_uncertainty(const CameraModel& c, const std::array<double, 81>& covariance, double step_px) {
  ProjectionUncertainty out;
  out.step_px = step_px;
  std::vector<double> valid;
  for (double v = 0; v <= c.height - 1 + 1e-9; v += step_px) {
    ++out.rows;
    int cols = 0;
    for (double u = 0; u <= c.width - 1 + 1e-9; u += step_px, ++cols) {
      if (!c.unproject_valid({u, v})) {
        out.grid_px.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      const auto S = projection_covariance(c, covariance, {u, v});
      const double rms = std::sqrt(std::max(0.0, S[0] + S[3]));
      if (rms > out.max_px || valid.empty()) out.max_px = rms, out.worst_px = {u, v};
      out.grid_px.push_back(rms);
      valid.push_back(rms);
    }
    out.cols = cols;
  }
  if (!out.grid_px.empty()) out.folded_fraction = 1.0 - double(valid.size()) / double(out.grid_px.size());
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + long(valid.size() / 2), valid.end());
    out.median_px = valid[valid.size() / 2];
  }
  return out;
}

}  // namespace humanpt::calib
