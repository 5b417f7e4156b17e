// The live mirror check from the TOB (tob_mirror_check.hpp).
#include <humanpt/camera_calibration/tob_mirror_check.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanpt::calib {
namespace {

constexpr double kMaxRotationDeg = 5.0;  // what PsvsParams accepts; beyond it the mirrors are broken

struct Fit {
  Eigen::Matrix<double, 6, 1> r;  // three row residuals (px), three side residuals (scaled to px)
  double depth_mm = 0;
  bool ok = false;
};

class SplitFit {
 public:
  SplitFit(const PsvsModel& parallel, const std::array<double, 3>& sides_sorted)
      : m_(parallel), sides_(sides_sorted) {
    K_ << m_.au_left(), 0, m_.params().u0L, 0, m_.av_left(), m_.params().v0L, 0, 0, 1;
    Kinv_ = K_.inverse();
  }

  // Residuals of one split for the left camera turned by `deg` (rotation vector, deg).
  Fit residuals(const std::array<Vec2, 3>& right, const std::array<Vec2, 3>& left, const Vec3& deg) const {
    Fit f;
    const Mat3 R = rotation_from_vector(deg2rad(1.0) * deg);
    const Mat3 H = K_ * R * Kinv_;  // the turned left camera's pixel -> the parallel camera's (psvs_model)
    std::array<Vec3, 3> P;
    for (int i = 0; i < 3; ++i) {
      const Vec3 q = H * Vec3(left[size_t(i)].x(), left[size_t(i)].y(), 1.0);
      const Vec2 l(q.x() / q.z(), q.y() / q.z());
      f.r(i) = (l.y() - m_.params().v0L) - (right[size_t(i)].y() - m_.params().v0R);
      const auto p = m_.triangulate_eq4({right[size_t(i)], l});
      if (!p || p->z() <= 0) return f;
      P[size_t(i)] = *p;
      f.depth_mm += p->z() / 3;
    }
    std::array<double, 3> d{(P[1] - P[2]).norm(), (P[2] - P[0]).norm(), (P[0] - P[1]).norm()};
    std::sort(d.begin(), d.end());
    // A side error of e mm is about e * au / z px in the image: the same unit as the rows.
    const double px_per_mm = m_.params().au / f.depth_mm;
    for (int k = 0; k < 3; ++k) f.r(3 + k) = (d[size_t(k)] - sides_[size_t(k)]) * px_per_mm;
    f.ok = true;
    return f;
  }

  // Gauss-Newton over the rotation (numeric Jacobian: three parameters, six residuals).
  Vec3 solve(const std::array<Vec2, 3>& right, const std::array<Vec2, 3>& left, Vec3 deg, double& cost) const {
    cost = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 12; ++it) {
      const Fit f0 = residuals(right, left, deg);
      if (!f0.ok) return deg;
      cost = f0.r.squaredNorm();
      Eigen::Matrix<double, 6, 3> J;
      for (int k = 0; k < 3; ++k) {
        Vec3 d = deg;
        d[k] += 1e-4;
        const Fit f1 = residuals(right, left, d);
        if (!f1.ok) return deg;
        J.col(k) = (f1.r - f0.r) / 1e-4;
      }
      const Vec3 step = (J.transpose() * J + 1e-9 * Mat3::Identity()).ldlt().solve(-J.transpose() * f0.r);
      deg += step;
      if (!deg.allFinite() || deg.norm() > 2 * kMaxRotationDeg) return deg;
      if (step.norm() < 1e-7) break;
    }
    const Fit f = residuals(right, left, deg);
    cost = f.ok ? f.r.squaredNorm() : std::numeric_limits<double>::infinity();
    return deg;
  }

 private:
  const PsvsModel& m_;
  std::array<double, 3> sides_;
  Mat3 K_, Kinv_;
};

}  // namespace

TobMirrorEstimate estimate_mirror_rotation(const PsvsModel& model, const TobLayout& layout,
                                           const std::vector<Vec2>& blobs_px, const Vec3& start_deg,
                                           double row_tolerance_px, double side_tolerance_mm) {
  TobMirrorEstimate out;
  const int n = std::min<int>(int(blobs_px.size()), 8);
  if (n < 6) {
    out.reason = std::to_string(blobs_px.size()) + " light blobs (the TOB's three sources in both views need 6)";
    return out;
  }
  PsvsParams pp = model.params();
  pp.left_rotation_deg.reset();
  const PsvsModel parallel(pp);
  std::array<double, 3> sides = layout.side_lengths_mm();
  std::sort(sides.begin(), sides.end());
  const SplitFit fit(parallel, sides);
  // A turn of at most kMaxRotationDeg moves a left pixel by about au * angle, plus the disparity range.
  const double max_row_px = model.params().av * deg2rad(kMaxRotationDeg) + 10;

  double best = std::numeric_limits<double>::infinity();
  std::array<int, 3> r{}, l{};
  for (r[0] = 0; r[0] < n; ++r[0])
    for (r[1] = r[0] + 1; r[1] < n; ++r[1])
      for (r[2] = r[1] + 1; r[2] < n; ++r[2])
        for (l[0] = 0; l[0] < n; ++l[0])
          for (l[1] = 0; l[1] < n; ++l[1])
            for (l[2] = 0; l[2] < n; ++l[2]) {
              const std::array<int, 6> all{r[0], r[1], r[2], l[0], l[1], l[2]};
              bool distinct = true;
              for (int a = 0; a < 6 && distinct; ++a)
                for (int b = a + 1; b < 6 && distinct; ++b) distinct = all[size_t(a)] != all[size_t(b)];
              if (!distinct) continue;
              std::array<Vec2, 3> R, L;
              bool plausible = true;
              for (int i = 0; i < 3 && plausible; ++i) {
                R[size_t(i)] = blobs_px[size_t(r[size_t(i)])], L[size_t(i)] = blobs_px[size_t(l[size_t(i)])];
                // The left view of a source lies to the right (positive disparity) and on about the same row.
                plausible = L[size_t(i)].x() - pp.u0L > R[size_t(i)].x() - pp.u0R - max_row_px &&
                            std::abs((L[size_t(i)].y() - pp.v0L) - (R[size_t(i)].y() - pp.v0R)) < max_row_px;
              }
              if (!plausible) continue;
              double cost = 0;
              Vec3 deg = fit.solve(R, L, start_deg, cost);
              if (!start_deg.isZero()) {  // a frame after a big turn of the screw: also from zero
                double c0 = 0;
                const Vec3 d0 = fit.solve(R, L, Vec3::Zero(), c0);
                if (c0 < cost) cost = c0, deg = d0;
              }
              if (!(cost < best) || deg.norm() > kMaxRotationDeg) continue;
              const Fit f = fit.residuals(R, L, deg);
              best = cost;
              out.found = true;
              out.left_rotation_deg = deg;
              out.rms_row_px = std::sqrt(f.r.head<3>().squaredNorm() / 3);
              out.rms_side_mm = std::sqrt(f.r.tail<3>().squaredNorm() / 3) * f.depth_mm / pp.au;
              out.distance_mm = f.depth_mm;
              out.right_blob = r, out.left_blob = l;
            }
  if (!out.found) {
    out.reason = "no split of the blobs into two views of the TOB fits a left-camera turn of at most 5 deg";
  } else if (out.rms_row_px > row_tolerance_px || out.rms_side_mm > side_tolerance_mm) {
    out.found = false;
    out.reason = "best fit leaves rows " + std::to_string(out.rms_row_px) + " px, sides " +
                 std::to_string(out.rms_side_mm) + " mm: not the TOB's three sources (or not the configured layout)";
  }
  return out;
}

}  // namespace humanpt::calib
