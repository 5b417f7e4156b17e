// Outlier rejection, corners, corner-keeping smoothing, resampling and the whole clean-up.
#include <humanpt/path/path.hpp>

#include "fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanpt::path {
namespace {

// Distance of p[i] from the total-least-squares line through the neighbours `idx`. Geometric, so it
// does not depend on how the samples are timed (an operator stopping at corners); on an arc of radius R
// it grows like d^2 / (2 R), d about two sample spacings (docs/path.md).
double one_sided_residual(const std::vector<Vec3>& p, int i, const std::vector<int>& idx) {
  std::vector<Vec3> q;
  for (int j : idx) q.push_back(p[j]);
  return detail::fit_line(q, 0, int(q.size()) - 1).distance(p[i]);
}

std::vector<double> arc_lengths(const std::vector<Vec3>& p) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  return s;
}

// Sharp vertex from the lines fitted to each side of corner c (points between the neighbouring
// corners, at most 30 mm away, leaving out +-guard_mm round the corner, which noise rounds off).
Vec3 refine_corner(const std::vector<Vec3>& p, const std::vector<double>& s, int prev, int c, int next,
                   double guard_mm) {
  constexpr double kSideMm = 30.0;
  std::vector<Vec3> before, after;
  for (int i = prev; i < c; ++i)
    if (s[c] - s[i] > guard_mm && s[c] - s[i] < kSideMm) before.push_back(p[i]);
  for (int i = c + 1; i <= next; ++i)
    if (s[i] - s[c] > guard_mm && s[i] - s[c] < kSideMm) after.push_back(p[i]);
  if (before.size() < 2 || after.size() < 2) return p[c];
  const detail::Line3 l1 = detail::fit_line(before, 0, int(before.size()) - 1);
  const detail::Line3 l2 = detail::fit_line(after, 0, int(after.size()) - 1);
  // Closest points of the two lines: solve for t1, t2 in l1(t1) - l2(t2) perpendicular to both.
  const Vec3 w = l1.point - l2.point;
  const double b = l1.dir.dot(l2.dir), d = l1.dir.dot(w), e = l2.dir.dot(w);
  const double den = 1 - b * b;
  if (den < 1e-6) return p[c];
  const double t1 = (b * e - d) / den, t2 = (e - b * d) / den;
  const Vec3 v = 0.5 * (l1.point + t1 * l1.dir + l2.point + t2 * l2.dir);
  return (v - p[c]).norm() < 3 * guard_mm ? v : p[c];
}

}  // namespace

std::vector<int> find_outliers(const std::vector<Vec3>& p, double threshold_mm, int half_window) {
  const int n = int(p.size());
  std::vector<bool> bad(n, false);
  auto residual = [&](int i) {
    std::vector<int> prev, next;
    for (int j = i - 1; j >= 0 && int(prev.size()) < half_window; --j)
      if (!bad[j]) prev.push_back(j);
    for (int j = i + 1; j < n && int(next.size()) < half_window; ++j)
      if (!bad[j]) next.push_back(j);
    double r = HUGE_VAL;
    // The smaller side wins, so a point next to a corner is judged by the side it lies on.
    if (prev.size() >= 2) r = std::min(r, one_sided_residual(p, i, prev));
    if (next.size() >= 2) r = std::min(r, one_sided_residual(p, i, next));
    return std::isfinite(r) ? r : 0.0;
  };
  for (int i = 0; i < n; ++i) bad[i] = residual(i) > threshold_mm;
  std::vector<int> out;
  std::vector<bool> second(n, false);
  for (int i = 0; i < n; ++i)
    if (bad[i]) second[i] = residual(i) > threshold_mm;
  for (int i = 0; i < n; ++i)
    if (second[i]) out.push_back(i);
  return out;
}

std::vector<int> find_corners(const std::vector<Vec3>& p, double angle_deg, double window_mm) {
  const int n = int(p.size());
  const std::vector<double> s = arc_lengths(p);
  std::vector<double> turn(n, 0.0);
  for (int i = 0; i < n; ++i) {
    int a = i, b = i;
    while (a > 0 && s[i] - s[a] < window_mm) --a;
    while (b < n - 1 && s[b] - s[i] < window_mm) ++b;
    const Vec3 u = p[i] - p[a], v = p[b] - p[i];
    // Both arms must be (almost) full, else the path ends here and the angle means nothing.
    if (u.norm() < 0.5 * window_mm || v.norm() < 0.5 * window_mm) continue;
    turn[i] = rad2deg(std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0)));
  }
  std::vector<int> corners;
  for (int i = 0; i < n; ++i) {
    if (turn[i] < angle_deg) continue;
    bool is_max = true;
    for (int j = 0; j < n && is_max; ++j)
      if (j != i && std::abs(s[j] - s[i]) <= window_mm && (turn[j] > turn[i] || (turn[j] == turn[i] && j < i)))
        is_max = false;
    if (is_max) corners.push_back(i);
  }
  return corners;
}

void check_options(const CleanOptions& o) {
  auto check = [](double v, const NumberRange& r, const char* name) {
    const std::string problem = number_problem(v, r);
    if (!problem.empty()) throw std::invalid_argument(std::string("clean_path: ") + name + ": " + problem);
  };
  check(o.outlier_mm, CleanLimits::outlier_mm(), "outlier_mm");
  check(o.outlier_half_window, NumberRange::closed(1, 1000), "outlier_half_window");
  check(o.corner_angle_deg, CleanLimits::corner_angle_deg(), "corner_angle_deg");
  check(o.corner_window_mm, CleanLimits::corner_window_mm(), "corner_window_mm");
  check(o.smooth_half_width_mm, CleanLimits::smooth_half_width_mm(), "smooth_half_width_mm");
  check(o.spacing_mm, CleanLimits::spacing_mm(), "spacing_mm");
  check(o.orientation_half_width_mm, CleanLimits::orientation_half_width_mm(), "orientation_half_width_mm");
  check(o.tolerance_mm, CleanLimits::tolerance_mm(), "tolerance_mm");
}

CleanResult clean_path(const RawPath& raw, const CleanOptions& o) {
  if (raw.p_mm.size() != raw.q.size()) throw std::invalid_argument("clean_path: positions and orientations differ in count");
  if (raw.p_mm.size() < 5)
    throw std::invalid_argument("clean_path: " + std::to_string(raw.p_mm.size()) + " points, need at least 5");
  for (std::size_t i = 0; i < raw.p_mm.size(); ++i)
    if (!raw.p_mm[i].allFinite() || !raw.q[i].coeffs().allFinite())
      throw std::invalid_argument("clean_path: point " + std::to_string(i) + " is not finite");
  check_options(o);

  CleanResult result;
  result.outliers = find_outliers(raw.p_mm, o.outlier_mm, o.outlier_half_window);
  std::vector<Vec3> p;
  std::vector<Quat> q;
  for (std::size_t i = 0, k = 0; i < raw.p_mm.size(); ++i) {
    if (k < result.outliers.size() && result.outliers[k] == int(i)) { ++k; continue; }
    p.push_back(raw.p_mm[i]);
    q.push_back(raw.q[i]);
  }
  if (p.size() < 5) throw std::invalid_argument("clean_path: fewer than 5 points left after outlier rejection");
  const std::vector<double> s = arc_lengths(p);
  const int n = int(p.size());

  // Pieces between corners; their ends are the refined vertices, so the corners stay sharp.
  std::vector<int> knots = find_corners(p, o.corner_angle_deg, o.corner_window_mm);
  knots.insert(knots.begin(), 0);
  knots.push_back(n - 1);
  std::vector<Vec3> vertex(knots.size());
  for (std::size_t k = 0; k < knots.size(); ++k) {
    vertex[k] = p[knots[k]];
    if (k > 0 && k + 1 < knots.size()) {
      vertex[k] = refine_corner(p, s, knots[k - 1], knots[k], knots[k + 1], 0.5 * o.corner_window_mm);
      result.corners_mm.push_back(vertex[k]);
    }
  }

  std::vector<PathSample> out;
  std::vector<int> breaks;
  std::vector<double> q_s;  // arc length of each kept raw orientation along the cleaned polyline
  std::vector<Quat> q_kept;
  double s_offset = 0;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const int a = knots[k], b = knots[k + 1];
    // Moving average along arc length, window clipped at the piece's ends so they stay fixed.
    std::vector<Vec3> poly{vertex[k]};
    std::vector<int> raw_of{-1};
    for (int i = a + 1; i < b; ++i) {
      const double h = std::min({o.smooth_half_width_mm, s[i] - s[a], s[b] - s[i]});
      Vec3 sum = Vec3::Zero();
      int count = 0;
      for (int j = a; j <= b; ++j)
        if (std::abs(s[j] - s[i]) <= h) {
          sum += j == a ? vertex[k] : j == b ? vertex[k + 1] : p[j];
          ++count;
        }
      poly.push_back(sum / count);
      raw_of.push_back(i);
    }
    poly.push_back(vertex[k + 1]);
    raw_of.push_back(-1);
    std::vector<double> ps(poly.size(), 0.0);
    for (std::size_t i = 1; i < poly.size(); ++i) ps[i] = ps[i - 1] + (poly[i] - poly[i - 1]).norm();
    for (std::size_t i = 0; i < poly.size(); ++i)
      if (raw_of[i] >= 0) { q_s.push_back(s_offset + ps[i]); q_kept.push_back(q[raw_of[i]]); }
    if (k == 0) { q_s.insert(q_s.begin(), 0.0); q_kept.insert(q_kept.begin(), q[a]); }
    if (k + 2 == knots.size()) { q_s.push_back(s_offset + ps.back()); q_kept.push_back(q[b]); }

    // Equal steps inside the piece: len / ceil(len / spacing) <= spacing, vertices hit exactly.
    const double len = ps.back();
    const int steps = std::max(1, int(std::ceil(len / o.spacing_mm - 1e-9)));
    if (k > 0) breaks.push_back(int(out.size()) - 1);
    std::size_t seg = 0;
    for (int j = (k == 0 ? 0 : 1); j <= steps; ++j) {
      const double t = len * j / steps;
      while (seg + 2 < ps.size() && ps[seg + 1] < t) ++seg;
      const double span = ps[seg + 1] - ps[seg];
      const double f = span > 0 ? std::clamp((t - ps[seg]) / span, 0.0, 1.0) : 0.0;
      PathSample sample;
      sample.s_mm = s_offset + t;
      sample.p_mm = j == steps ? poly.back() : Vec3(poly[seg] + f * (poly[seg + 1] - poly[seg]));
      out.push_back(sample);
    }
    s_offset += len;
  }

  std::vector<double> s_out(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) s_out[i] = out[i].s_mm;
  const std::vector<Quat> q_out = smooth_orientations(q_s, q_kept, s_out, o.orientation_half_width_mm);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].q = q_out[i];

  result.segments = segment_path(out, o.tolerance_mm, breaks);
  result.path = std::move(out);
  return result;
}

}  // namespace humanpt::path
