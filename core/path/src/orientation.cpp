// Orientation smoothing on unit quaternions: weighted means in the tangent space (log map).
#include <humanpt/path/path.hpp>

#include <cmath>
#include <stdexcept>

namespace humanpt::path {
namespace {

Vec3 log_map(const Quat& q) {  // rotation vector (rad) of a unit quaternion, w >= 0 taken
  Quat u = q.w() < 0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  const double vn = u.vec().norm();
  if (vn < 1e-12) return 2 * u.vec();
  return 2 * std::atan2(vn, u.w()) * u.vec() / vn;
}

Quat exp_map(const Vec3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, v / angle));
}

}  // namespace

Quat mean_quaternion(const std::vector<Quat>& q, const std::vector<double>& w) {
  if (q.empty() || q.size() != w.size()) throw std::invalid_argument("mean_quaternion: empty or mismatched input");
  Quat mean = q.front().normalized();
  // A few Gauss-Newton steps of the Karcher mean; the log map takes the short way (q ~ -q).
  for (int it = 0; it < 5; ++it) {
    Vec3 sum = Vec3::Zero();
    double wsum = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      sum += w[i] * log_map(mean.conjugate() * q[i].normalized());
      wsum += w[i];
    }
    if (wsum <= 0) break;
    const Vec3 step = sum / wsum;
    mean = (mean * exp_map(step)).normalized();
    if (step.norm() < 1e-12) break;
  }
  return mean;
}

std::vector<Quat> smooth_orientations(const std::vector<double>& s_mm, const std::vector<Quat>& q,
                                      const std::vector<double>& s_out_mm, double half_width_mm) {
  if (s_mm.empty() || s_mm.size() != q.size()) throw std::invalid_argument("smooth_orientations: empty or mismatched input");
  const double sigma = std::max(half_width_mm / 2, 1e-9);
  std::vector<Quat> out;
  out.reserve(s_out_mm.size());
  for (double s : s_out_mm) {
    std::vector<Quat> win;
    std::vector<double> w;
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < s_mm.size(); ++i) {
      const double d = s_mm[i] - s;
      if (std::abs(d) < std::abs(s_mm[nearest] - s)) nearest = i;
      if (std::abs(d) <= half_width_mm) {
        win.push_back(q[i]);
        w.push_back(std::exp(-0.5 * d * d / (sigma * sigma)));
      }
    }
    if (win.empty()) { out.push_back(q[nearest].normalized()); continue; }
    // Start the mean at the nearest sample so the tangent space is local.
    win.insert(win.begin(), q[nearest]);
    w.insert(w.begin(), 0.0);
    out.push_back(mean_quaternion(win, w));
  }
  return out;
}

}  // namespace humanpt::path
