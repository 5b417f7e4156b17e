// Putting planar targets' detection orders back (target_order.hpp).
#include "target_order.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanpt::handeye::detail {
namespace {

double angle_of(const Mat3& R) { return Eigen::AngleAxisd(R).angle(); }

// A turn of the target's plane about its centre c by `deg` (about the plane's normal, z): the point
// permutation it induces, point k landing on point perm[k]; empty when it does not map the points onto
// themselves.
struct Turn {
  int deg = 0;
  Pose g = Pose::Identity();  // X -> g X
  std::vector<int> perm;
};

std::vector<Turn> symmetric_turns(const std::vector<Vec3>& pts) {
  std::vector<Turn> out;
  if (pts.size() < 4) return out;
  Vec3 c = Vec3::Zero();
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (const Vec3& p : pts) c += p, zmin = std::min(zmin, p.z()), zmax = std::max(zmax, p.z());
  c /= double(pts.size());
  double extent = 0;
  for (const Vec3& p : pts) extent = std::max(extent, (p - c).norm());
  if (!(extent > 0) || zmax - zmin > 1e-9 * extent) return out;  // not a plane z = const
  const double tol = 1e-5 * extent;  // the points may come as floats (cv::Point3f)
  for (int deg : {90, 180, 270}) {
    Turn t;
    t.deg = deg;
    t.g.linear() = Eigen::AngleAxisd(deg * kPi / 180, Vec3::UnitZ()).toRotationMatrix();
    t.g.translation() = c - t.g.linear() * c;
    bool ok = true;
    for (std::size_t k = 0; k < pts.size() && ok; ++k) {
      const Vec3 q = t.g * pts[k];
      int best = -1;
      for (std::size_t j = 0; j < pts.size(); ++j)
        if ((pts[j] - q).norm() < tol) best = int(j);
      ok = best >= 0;
      t.perm.push_back(best);
    }
    if (ok) out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

std::vector<TurnedStation> align_target_orders(std::vector<Station>& stations, const std::vector<Pose>& cTo,
                                               const std::vector<bool>& usable) {
  std::vector<TurnedStation> changed;
  if (stations.empty()) return changed;
  const std::vector<Vec3>& ref_pts = stations.front().target_mm;
  for (const Station& s : stations) {
    if (s.target_mm.size() != ref_pts.size()) return changed;
    for (std::size_t k = 0; k < ref_pts.size(); ++k)
      if ((s.target_mm[k] - ref_pts[k]).norm() > 1e-9 * (1 + ref_pts[k].norm())) return changed;
  }
  std::vector<Turn> turns = symmetric_turns(ref_pts);
  if (turns.empty()) return changed;
  Turn identity;
  for (std::size_t k = 0; k < ref_pts.size(); ++k) identity.perm.push_back(int(k));
  turns.insert(turns.begin(), identity);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < stations.size(); ++i)
    if (usable[i]) idx.push_back(i);
  const std::size_t n = idx.size();
  if (n < 3) return changed;
  // A station found turned by g has cTo = cTo_true g (its labels are the true points turned): candidate h
  // undoes it, cTo h^-1. Pair (a, b): flange motion A = bTf_a^-1 bTf_b, camera motion B = cTo_a cTo_b^-1.
  auto mismatch = [&](std::size_t a, std::size_t b, const Turn& ha, const Turn& hb) {
    const Mat3 A = stations[idx[a]].bTf.linear().transpose() * stations[idx[b]].bTf.linear();
    const Mat3 B = cTo[idx[a]].linear() * ha.g.linear().transpose() * hb.g.linear() * cTo[idx[b]].linear().transpose();
    return std::abs(angle_of(A) - angle_of(B));
  };
  auto total = [&](const std::vector<int>& h) {
    double sum = 0;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) sum += mismatch(a, b, turns[h[a]], turns[h[b]]);
    return sum;
  };
  const std::vector<int> as_found(n, 0);
  const double cost_as_found = total(as_found);
  std::vector<int> best = as_found;
  double best_cost = cost_as_found;
  // Each station in turn as the reference (its order taken as right): every other station takes the turn
  // that fits its motion to the reference best.
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<int> h(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (i == r) continue;
      double m_best = std::numeric_limits<double>::infinity();
      for (std::size_t t = 0; t < turns.size(); ++t) {
        const double m = mismatch(r, i, turns[0], turns[t]);
        if (m < m_best) m_best = m, h[i] = int(t);
      }
    }
    const double c = total(h);
    if (c < best_cost) best_cost = c, best = h;
  }
  if (best == as_found) return changed;
  // Only a clear improvement: the pairs' mean angle mismatch at least 4 times smaller and the as-found one
  // above 1 deg (noise and a wrong robot pose move it by far less than a quarter turn).
  const double pairs = double(n * (n - 1) / 2);
  if (!(best_cost < 0.25 * cost_as_found && cost_as_found / pairs > 1.0 * kPi / 180)) return changed;
  // The assignment is relative: keep the order most stations were found in (the majority's turn undone).
  std::vector<int> count(turns.size(), 0);
  for (int t : best) ++count[std::size_t(t)];
  const int majority = int(std::max_element(count.begin(), count.end()) - count.begin());
  for (std::size_t i = 0; i < n; ++i) {
    // The relative turn to the majority: h_i h_m^-1 (the turns form a cyclic group: degrees subtract).
    const int deg = ((turns[std::size_t(best[i])].deg - turns[std::size_t(majority)].deg) % 360 + 360) % 360;
    if (deg == 0) continue;
    const auto rel = std::find_if(turns.begin(), turns.end(), [&](const Turn& t) { return t.deg == deg; });
    if (rel == turns.end()) continue;  // not a symmetry of this target (cannot happen in a cyclic group)
    // Found with labels X_k, cTo = cTo_true h: image point k shows the true point h X_k, its new label.
    Station& s = stations[idx[i]];
    std::vector<Vec3> relabelled(s.target_mm.size());
    for (std::size_t k = 0; k < s.target_mm.size(); ++k) relabelled[k] = ref_pts[std::size_t(rel->perm[k])];
    s.target_mm = std::move(relabelled);
    changed.push_back({idx[i], deg});
  }
  return changed;
}

}  // namespace humanpt::handeye::detail
