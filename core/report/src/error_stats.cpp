#include <humanpt/report/error_stats.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace humanpt::report {

double wrap_angle_deg(double deg) {
  double w = std::fmod(deg + 180.0, 360.0);
  if (w < 0) w += 360.0;
  return w - 180.0;
}

ErrorTable compute_errors(const std::vector<StateVector>& measured, const std::vector<StateVector>& truth) {
  if (measured.size() != truth.size())
    throw std::invalid_argument("compute_errors: " + std::to_string(measured.size()) + " measured vs " +
                                std::to_string(truth.size()) + " true states");
  if (measured.empty()) throw std::invalid_argument("compute_errors: no samples");
  const std::size_t n = measured.size();
  std::vector<AxisValues> errors(n);
  ErrorTable t;
  t.samples = n;
  for (std::size_t k = 0; k < n; ++k) {
    const auto m = measured[k].as_array();
    const auto g = truth[k].as_array();
    for (std::size_t i = 0; i < 6; ++i) {
      const double e = i < 3 ? m[i] - g[i] : wrap_angle_deg(m[i] - g[i]);
      errors[k][i] = e;
      t.me[i] += e;
      t.mae[i] += std::abs(e);
      t.max_e[i] = std::max(t.max_e[i], std::abs(e));
    }
  }
  for (std::size_t i = 0; i < 6; ++i) {
    t.me[i] /= n;
    t.mae[i] /= n;
  }
  // Second pass about the mean: no cancellation when the bias is large against the spread.
  AxisValues ss{};
  for (const auto& e : errors)
    for (std::size_t i = 0; i < 6; ++i) ss[i] += (e[i] - t.me[i]) * (e[i] - t.me[i]);
  for (std::size_t i = 0; i < 6; ++i) t.sd[i] = n > 1 ? std::sqrt(ss[i] / (n - 1)) : 0.0;
  return t;
}

ErrorTable compute_errors(const std::vector<RecordRow>& rows, bool tip) {
  std::vector<StateVector> measured, truth;
  for (const auto& r : rows) {
    const auto& m = tip ? r.X_WP : r.X_WG;
    const auto& g = tip ? r.true_X_WP : r.true_X_WG;
    if (m && g) {
      measured.push_back(*m);
      truth.push_back(*g);
    }
  }
  if (measured.empty())
    throw std::invalid_argument(std::string("compute_errors: no row has both a measured and a true ") +
                                (tip ? "tip state X_WP" : "state X_WG"));
  ErrorTable t = compute_errors(measured, truth);
  t.state = tip ? "X_WP" : "X_WG";
  return t;
}

double distance_to_circle(const Vec3& p, const Vec3& centre, const Vec3& normal, double radius_mm) {
  if (!(normal.norm() > 0)) throw std::invalid_argument("distance_to_circle: zero normal");
  if (radius_mm < 0) throw std::invalid_argument("distance_to_circle: negative radius");
  const Vec3 n = normal.normalized();
  const Vec3 q = p - centre;
  const double h = q.dot(n);                 // height above the circle's plane
  const double rho = (q - h * n).norm();     // distance from the axis, in the plane
  return std::hypot(h, rho - radius_mm);     // nearest circle point lies in the half-plane through p
}

double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& vertices, bool closed) {
  if (vertices.empty()) throw std::invalid_argument("distance_to_polyline: no vertices");
  if (vertices.size() == 1) return (p - vertices[0]).norm();
  double best = std::numeric_limits<double>::infinity();
  const std::size_t segments = closed ? vertices.size() : vertices.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec3& a = vertices[i];
    const Vec3 ab = vertices[(i + 1) % vertices.size()] - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + s * ab)).norm());
  }
  return best;
}

DistanceSummary summarize_distances(const std::vector<double>& distances_mm) {
  if (distances_mm.empty()) throw std::invalid_argument("summarize_distances: no distances");
  DistanceSummary s;
  s.count = distances_mm.size();
  double sum = 0, sum_sq = 0;
  for (double d : distances_mm) {
    sum += d;
    sum_sq += d * d;
    s.max_mm = std::max(s.max_mm, d);
  }
  s.mean_mm = sum / s.count;
  s.rms_mm = std::sqrt(sum_sq / s.count);
  return s;
}

}  // namespace humanpt::report
