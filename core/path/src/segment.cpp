// Split-and-merge segmentation into lines and circular arcs.
#include <humanpt/path/path.hpp>

#include "fit.hpp"

#include <algorithm>
#include <cmath>

namespace humanpt::path {
namespace {

using detail::fit_circle;
using detail::fit_line;

std::vector<Vec3> positions(const std::vector<PathSample>& path) {
  std::vector<Vec3> p;
  for (const auto& s : path) p.push_back(s.p_mm);
  return p;
}

Segment line_segment(const std::vector<Vec3>& p, int a, int b) {
  Segment seg;
  seg.kind = SegmentKind::kLine;
  seg.first = a;
  seg.last = b;
  const detail::Line3 l = fit_line(p, a, b);
  for (int i = a; i <= b; ++i) seg.max_error_mm = std::max(seg.max_error_mm, l.distance(p[i]));
  seg.start_mm = l.project(p[a]);
  seg.end_mm = l.project(p[b]);
  return seg;
}

// An arc, or ok = false when no sensible circle fits (too few points, nearly straight, full turn).
bool arc_segment(const std::vector<Vec3>& p, int a, int b, Segment& seg) {
  const detail::Circle3 c = fit_circle(p, a, b);
  if (!c.ok || c.radius > 1e5) return false;
  seg = Segment{};
  seg.kind = SegmentKind::kArc;
  seg.first = a;
  seg.last = b;
  seg.centre_mm = c.centre;
  seg.radius_mm = c.radius;
  seg.normal = c.normal;
  const int mid = (a + b) / 2;
  // Normal so that the motion is counter-clockwise about it (angles increase along the path).
  if ((p[a] - c.centre).cross(p[mid] - c.centre).dot(seg.normal) < 0 ||
      ((p[a] - c.centre).cross(p[b] - c.centre).dot(seg.normal) < 0 && mid == a))
    seg.normal = -seg.normal;
  const Vec3 d0 = p[a] - c.centre;
  seg.u_axis = (d0 - seg.normal * seg.normal.dot(d0)).normalized();
  const Vec3 v_axis = seg.normal.cross(seg.u_axis);
  double prev = 0, unwrapped = 0;
  for (int i = a; i <= b; ++i) {
    const Vec3 d = p[i] - c.centre;
    const double ang = std::atan2(d.dot(v_axis), d.dot(seg.u_axis));
    double step = ang - prev;
    while (step > kPi) step -= 2 * kPi;
    while (step < -kPi) step += 2 * kPi;
    unwrapped += step;
    prev = ang;
    seg.max_error_mm = std::max(seg.max_error_mm, c.distance(p[i]));
  }
  seg.start_angle_deg = 0;
  seg.end_angle_deg = rad2deg(unwrapped);
  return seg.end_angle_deg > 0 && seg.end_angle_deg < 359;
}

// Index in (a, b) farthest from the chord p[a]p[b] (from p[a] when the chord is degenerate).
int worst_point(const std::vector<Vec3>& p, int a, int b) {
  const Vec3 chord = p[b] - p[a];
  const double len = chord.norm();
  int worst = (a + b) / 2;
  double best = -1;
  for (int i = a + 1; i < b; ++i) {
    const Vec3 d = p[i] - p[a];
    const double dist = len > 1e-9 ? d.cross(chord).norm() / len : d.norm();
    if (dist > best) { best = dist; worst = i; }
  }
  return worst;
}

void split(const std::vector<Vec3>& p, int a, int b, double tol, std::vector<Segment>& out) {
  Segment line = line_segment(p, a, b);
  if (line.max_error_mm <= tol || b - a < 2) { out.push_back(line); return; }
  Segment arc;
  if (arc_segment(p, a, b, arc) && arc.max_error_mm <= tol) { out.push_back(arc); return; }
  const int k = worst_point(p, a, b);
  split(p, a, k, tol, out);
  split(p, k, b, tol, out);
}

}  // namespace

const char* to_string(SegmentKind kind) { return kind == SegmentKind::kLine ? "line" : "arc"; }

std::vector<Segment> segment_path(std::vector<PathSample>& path, double tol, const std::vector<int>& breaks) {
  const std::vector<Vec3> p = positions(path);
  std::vector<Segment> segs;
  if (p.size() < 2) return segs;
  std::vector<int> cuts{0};
  for (int b : breaks)
    if (b > cuts.back() && b < int(p.size()) - 1) cuts.push_back(b);
  cuts.push_back(int(p.size()) - 1);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) split(p, cuts[k], cuts[k + 1], tol, segs);

  // Merge neighbours of the same kind while the merged fit stays within tolerance.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
      if (segs[i].kind != segs[i + 1].kind) continue;
      const int a = segs[i].first, b = segs[i + 1].last;
      Segment m;
      bool ok;
      if (segs[i].kind == SegmentKind::kLine) {
        m = line_segment(p, a, b);
        ok = true;
      } else {
        ok = arc_segment(p, a, b, m);
      }
      if (ok && m.max_error_mm <= tol) {
        segs[i] = m;
        segs.erase(segs.begin() + long(i) + 1);
        merged = true;
        break;
      }
    }
  }
  for (std::size_t k = 0; k < segs.size(); ++k) {
    segs[k].s_start_mm = path[segs[k].first].s_mm;
    segs[k].s_end_mm = path[segs[k].last].s_mm;
    for (int i = segs[k].first; i <= segs[k].last; ++i) path[i].segment = int(k);
  }
  return segs;
}

}  // namespace humanpt::path
