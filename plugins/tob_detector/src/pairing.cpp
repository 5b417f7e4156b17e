#include <humanpt/detector/pairing.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace humanpt {
namespace {
// Sides by label pair: side k is opposite source k, i.e. between the other two.
constexpr int kSideEnds[3][2] = {{1, 2}, {2, 0}, {0, 1}};
}  // namespace

Pairer::Pairer(const PsvsModel& model, const TobLayout& layout, const DetectorParams& params)
    : model_(model), layout_(layout), p_(params), sides_(layout.side_lengths_mm()) {
  // The disparity of a source depends on x as well; widen the axis values by the TOB's size.
  min_disp_px_ = 0.9 * model_.disparity_at_depth_px(p_.max_range_mm);
  max_disp_px_ = 1.1 * model_.disparity_at_depth_px(p_.min_range_mm);
}

bool Pairer::side_ok(double measured, double expected) const {
  return std::abs(measured - expected) <= p_.side_tolerance_mm + p_.side_tolerance_rel * expected;
}

std::optional<Pairer::Candidate> Pairer::test_pair(const std::vector<Blob>& blobs, int r, int l, const Vec2& ur,
                                                  const Vec2& ul) const {
  const auto& mp = model_.params();
  // The row and disparity tests of the parallel model hold on the rectified left pixel (a measured mirror
  // misalignment, psvs.left_rotation_deg; identity without one).
  const Vec2 ulp = model_.rectify_left(ul);
  const double disp = (ulp.x() - mp.u0L) - (ur.x() - mp.u0R);
  if (disp < min_disp_px_ || disp > max_disp_px_) return std::nullopt;
  if (std::abs((ulp.y() - mp.v0L) - (ur.y() - mp.v0R)) > 4 * p_.row_tolerance_px + 2) return std::nullopt;
  const StereoPoint s{ur, ul};
  const auto ml = model_.triangulate_ml(s);
  if (!ml) return std::nullopt;
  const double res = model_.reprojection_error_px(*ml, s);
  if (res > p_.row_tolerance_px) return std::nullopt;
  if (ml->z() < p_.min_range_mm || ml->z() > p_.max_range_mm) return std::nullopt;
  // Both views of one source have about the same size, and not much less than a disc of the
  // layout's diameter at that depth: this keeps small specks out of the pairs.
  const double ar = blobs[static_cast<std::size_t>(r)].area_px, al = blobs[static_cast<std::size_t>(l)].area_px;
  if (std::max(ar, al) > 3.0 * std::min(ar, al)) return std::nullopt;
  const double d_px = mp.au * layout_.source_diameter_mm / (ml->z() + mp.b_mm / 2);
  const double min_area = 0.2 * 0.785 * d_px * d_px * std::cos(deg2rad(p_.max_tilt_deg));
  if (std::min(ar, al) < min_area) return std::nullopt;
  const Vec3 p = p_.triangulation == Triangulation::Eq4 ? *model_.triangulate_eq4(s) : *ml;
  return Candidate{r, l, ur, ul, p, res};
}

std::optional<double> Pairer::layout_cost(const Vec3 (&P)[3]) const {
  double cost = 0;
  for (int s = 0; s < 3; ++s) {
    const double d = (P[kSideEnds[s][0]] - P[kSideEnds[s][1]]).norm();
    if (!side_ok(d, sides_[static_cast<std::size_t>(s)])) return std::nullopt;
    cost += (d - sides_[static_cast<std::size_t>(s)]) * (d - sides_[static_cast<std::size_t>(s)]);
  }
  // Chirality (PSVS_MODEL.md): w = Rb x Ra points away from the camera.
  const Vec3 G = (P[0] + P[1] + P[2]) / 3;
  if ((P[1] - G).cross(P[0] - G).dot(G) <= 0) return std::nullopt;
  return cost;
}

std::vector<Pairer::Candidate> Pairer::candidates(const std::vector<Blob>& blobs) const {
  std::vector<Candidate> out;
  std::vector<Vec2> und(blobs.size());
  for (std::size_t i = 0; i < blobs.size(); ++i) und[i] = model_.undistort(blobs[i].centre_px);
  for (std::size_t r = 0; r < blobs.size(); ++r)
    for (std::size_t l = 0; l < blobs.size(); ++l)
      if (r != l)
        if (auto c = test_pair(blobs, int(r), int(l), und[r], und[l])) out.push_back(*c);
  return out;
}

SourcePair Pairer::to_pair(const Candidate& c, SourceLabel label) {
  SourcePair sp;
  sp.label = label;
  sp.right_blob = c.right, sp.left_blob = c.left;
  sp.right_px = c.r_px, sp.left_px = c.l_px;
  sp.point_mm = c.p_mm;
  return sp;
}

PairingResult Pairer::pair(const std::vector<Blob>& blobs, const std::vector<SourcePair>& previous) const {
  PairingResult res;
  const auto cand = candidates(blobs);
  auto disjoint = [](const Candidate& a, const Candidate& b) {
    return a.right != b.right && a.right != b.left && a.left != b.right && a.left != b.left;
  };

  // Three sources: every triple of disjoint candidates, every labelling; keep the best consistent one.
  double best = std::numeric_limits<double>::infinity();
  std::array<int, 3> best_idx{-1, -1, -1};  // candidate index for label A, B, C
  const std::size_t n = cand.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!disjoint(cand[i], cand[j])) continue;
      for (std::size_t k = j + 1; k < n; ++k) {
        if (!disjoint(cand[i], cand[k]) || !disjoint(cand[j], cand[k])) continue;
        std::array<int, 3> perm{int(i), int(j), int(k)};
        std::sort(perm.begin(), perm.end());
        do {
          const Vec3 P[3] = {cand[perm[0]].p_mm, cand[perm[1]].p_mm, cand[perm[2]].p_mm};
          const auto cost = layout_cost(P);
          if (!cost) continue;
          double score = *cost;
          for (int s = 0; s < 3; ++s) score += 0.01 * cand[perm[s]].residual_px;
          // Symmetric layouts: prefer the labelling that moved least since the last frame.
          if (previous.size() == 3)
            for (int s = 0; s < 3; ++s) score += 1e-3 * (P[s] - previous[s].point_mm).squaredNorm();
          if (score < best) best = score, best_idx = perm;
        } while (std::next_permutation(perm.begin(), perm.end()));
      }
    }
  if (best_idx[0] >= 0) {
    for (int s = 0; s < 3; ++s) res.pairs.push_back(to_pair(cand[best_idx[s]], static_cast<SourceLabel>(s)));
    return res;
  }

  // Two sources: a pair of candidates whose distance is one of the layout's sides.
  double best2 = std::numeric_limits<double>::infinity();
  int b0 = -1, b1 = -1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!disjoint(cand[i], cand[j])) continue;
      const double d = (cand[i].p_mm - cand[j].p_mm).norm();
      for (int s = 0; s < 3; ++s)
        if (side_ok(d, sides_[s])) {
          const double score = std::abs(d - sides_[s]) + 0.01 * (cand[i].residual_px + cand[j].residual_px);
          if (score < best2) best2 = score, b0 = int(i), b1 = int(j);
        }
    }
  if (b0 >= 0) {
    res.pairs.push_back(to_pair(cand[b0], SourceLabel::Unknown));
    res.pairs.push_back(to_pair(cand[b1], SourceLabel::Unknown));
    label_partial(res.pairs, previous);
    res.error = "only two sources found";
    return res;
  }
  // One source: only when it is the only pair there is; among several inconsistent pairs any choice
  // would be a guess.
  if (n == 1) {
    res.pairs.push_back(to_pair(cand[0], SourceLabel::Unknown));
    label_partial(res.pairs, previous);
    res.error = "only one source found";
    return res;
  }
  if (n > 1) {
    res.error = "blobs pair up but match no part of the TOB layout";
    return res;
  }
  res.error = blobs.empty() ? "no light blobs found" : "no blobs pair up on a scan line";
  return res;
}

std::vector<SourcePair> Pairer::check_labelled(const std::vector<Blob>& blobs, const std::array<int, 6>& idx) const {
  std::vector<SourcePair> out;
  out.reserve(3);
  Vec3 P[3];
  for (int k = 0; k < 3; ++k) {
    const int r = idx[static_cast<std::size_t>(k)], l = idx[static_cast<std::size_t>(k + 3)];
    const auto c = test_pair(blobs, r, l, model_.undistort(blobs[static_cast<std::size_t>(r)].centre_px),
                             model_.undistort(blobs[static_cast<std::size_t>(l)].centre_px));
    if (!c) return {};
    out.push_back(to_pair(*c, static_cast<SourceLabel>(k)));
    P[k] = c->p_mm;
  }
  if (!layout_cost(P)) return {};
  return out;
}

void Pairer::label_partial(std::vector<SourcePair>& pairs, const std::vector<SourcePair>& previous) const {
  // A partial view has no geometry to tell the labels apart; the previous frame does, when it is close.
  if (previous.empty()) return;
  const double gate_mm = 0.4 * std::min({sides_[0], sides_[1], sides_[2]});
  bool used[3] = {false, false, false};
  for (auto& sp : pairs) {
    double best = gate_mm;
    int label = -1;
    for (const auto& prev : previous) {
      const int l = static_cast<int>(prev.label);
      if (l > 2 || used[l]) continue;
      const double d = (prev.point_mm - sp.point_mm).norm();
      if (d < best) best = d, label = l;
    }
    if (label >= 0) sp.label = static_cast<SourceLabel>(label), used[label] = true;
  }
}

}  // namespace humanpt
