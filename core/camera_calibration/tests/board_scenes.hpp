#pragma once
// Rendered board views with their truth, shared by the camera calibration tests (and bench_calibration).
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/psvs/board_render.hpp>

#include <opencv2/core.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace humanpt::calib::testing {

/// The test camera: 800 x 600, a wide-angle lens with visible barrel distortion.
inline BoardCamera test_camera() {
  BoardCamera c;
  c.width = 800, c.height = 600;
  c.fx = 820, c.fy = 815, c.cx = 403.2, c.cy = 296.7;
  c.distortion = {-0.28, 0.11, 0.0012, -0.0009, -0.02};
  return c;
}

inline BoardPattern::Kind pattern_kind(BoardKind k) {
  return k == BoardKind::chessboard ? BoardPattern::Kind::chessboard
         : k == BoardKind::circles  ? BoardPattern::Kind::circles
                                    : BoardPattern::Kind::squares;
}

inline BoardPattern pattern_of(const BoardSpec& s) {
  BoardPattern p;
  p.kind = pattern_kind(s.kind);
  p.cols = s.cols, p.rows = s.rows, p.square_mm = s.square_mm, p.pitch_mm = s.pitch_mm;
  return p;
}

/// A calibration set: `n` views spread over the image (board centres over the middle `spread` of it), tilted 15-50 deg in varied directions, all features
/// inside the image. Deterministic for a seed.
struct RenderedView {
  BoardView view;
  Pose cTb;
};
inline std::vector<RenderedView> calibration_views(const BoardSpec& spec, const BoardCamera& cam, int n,
                                                   const BoardRenderOptions& opt, unsigned seed, double z_mm = 520,
                                                   double spread = 0.6) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const BoardPattern pat = pattern_of(spec);
  std::vector<RenderedView> out;
  int attempts = 0;
  while (int(out.size()) < n && attempts++ < 50 * n) {
    // Board centres on a jittered 5 x 4 grid over the image (the corners of the image covered), tilted
    // 25-50 deg about axes that turn from view to view.
    const int k = int(out.size());
    const double lo = 0.5 - 0.5 * spread;
    const double gu = lo + spread * ((k % 5) + 0.5 + 0.3 * U(rng)) / 5.0;
    const double gv = lo + spread * (((k / 5) % 4) + 0.5 + 0.3 * U(rng)) / 4.0;
    const double z = z_mm * (1 + 0.15 * U(rng));
    const Vec2 ideal = cam.undistort(Vec2(gu * cam.width, gv * cam.height));
    const Vec3 c((ideal.x() - cam.cx) / cam.fx * z, (ideal.y() - cam.cy) / cam.fy * z, z);
    const double tilt = 25 + 25 * (0.5 + 0.5 * U(rng));
    Pose cTb = board_pose(pat, c, tilt, 67.5 * k + 20 * U(rng), 20 * U(rng));
    BoardRenderOptions o = opt;
    o.seed = opt.seed * 1000003u + seed * 7919u + unsigned(out.size());
    // The whole board (its quiet zone too) inside the image: detectors need the outline.
    bool inside = true;
    auto e = pat.extent_mm();
    const double quiet = 0.6 * (pat.kind == BoardPattern::Kind::squares ? pat.pitch_mm : pat.square_mm);
    e[0] += quiet, e[1] -= quiet, e[2] += quiet, e[3] -= quiet;  // part of the margin may leave the image
    for (double x : {e[0], e[1]})
      for (double y : {e[2], e[3]}) {
        const Vec3 p = cTb * Vec3(x, y, 0);
        const Vec2 px = cam.distort(cam.project_ideal(p));
        inside = inside && px.x() > 5 && px.y() > 5 && px.x() < cam.width - 6 && px.y() < cam.height - 6;
      }
    if (!inside) continue;
    BoardView v = render_board(pat, cam, cTb, o);
    if (!v.all_inside) continue;
    out.push_back({std::move(v), cTb});
  }
  return out;
}

/// The capture plan docs/calibration.md gives a technician: `n` views whose board positions step over a 5 x 4
/// grid spanning the whole image, the outer ones pushed against the image's edges and corners (the board,
/// its quiet zone mostly, wholly inside), at 0.85-1.15 x `z_mm`, tilted 25-50 deg about axes that turn from
/// view to view. Deterministic for a seed. Boards must also be wholly inside every camera of `also_inside`
/// (a PSVS's other virtual camera: the n-th right and left views show the board in the same place).
/// `positions`: the board positions instead of the 5 x 4 grid, as fractions of the image (0 and 1 its
/// edges), used in turn; a position at the image's corner gets a view square to the image.
inline std::vector<RenderedView> edge_to_edge_views(const BoardSpec& spec, const BoardCamera& cam, int n,
                                                    const BoardRenderOptions& opt, unsigned seed, double z_mm = 520,
                                                    const std::vector<BoardCamera>& also_inside = {},
                                                    const std::vector<Vec2>& positions = {}) {
  std::vector<const BoardCamera*> cams{&cam};
  for (const auto& c : also_inside) cams.push_back(&c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const BoardPattern pat = pattern_of(spec);
  auto e = pat.extent_mm();
  const double quiet = 0.6 * (pat.kind == BoardPattern::Kind::squares ? pat.pitch_mm : pat.square_mm);
  e[0] += quiet, e[1] -= quiet, e[2] += quiet, e[3] -= quiet;  // part of the margin may leave the image
  // The outline, sampled (a distorted edge bows: its middle may be the extreme).
  std::vector<Vec3> outline;
  for (int k = 0; k <= 16; ++k) {
    const double a = k / 16.0;
    outline.emplace_back(e[0] + a * (e[1] - e[0]), e[2], 0), outline.emplace_back(e[0] + a * (e[1] - e[0]), e[3], 0);
    outline.emplace_back(e[0], e[2] + a * (e[3] - e[2]), 0), outline.emplace_back(e[1], e[2] + a * (e[3] - e[2]), 0);
  }
  const double margin = 6;
  std::vector<RenderedView> out;
  int attempts = 0;
  while (int(out.size()) < n && attempts++ < 50 * n) {
    const int k = int(out.size());
    const Vec2 g = positions.empty() ? Vec2((k % 5) / 4.0, ((k / 5) % 4) / 3.0) : positions[size_t(k) % positions.size()];
    const double gu = g.x(), gv = g.y();
    const double z = z_mm * (1 + 0.15 * U(rng));
    const Vec2 ideal = cam.undistort(Vec2(margin + gu * (cam.width - 1 - 2 * margin), margin + gv * (cam.height - 1 - 2 * margin)));
    Vec3 c((ideal.x() - cam.cx) / cam.fx * z, (ideal.y() - cam.cy) / cam.fy * z, z);
    const double tilt = 25 + 25 * (0.5 + 0.5 * U(rng));
    // The four corner views square to the image (little roll), so that the board's corner reaches the image's.
    const bool corner_view = (gu == 0 || gu == 1) && (gv == 0 || gv == 1);
    const double axis = 67.5 * k + 20 * U(rng), roll = (corner_view ? 3 : 20) * U(rng);
    // Slide the board parallel to the image until its outline is inside (the outer views then touch the
    // edges): the step is the overshoot in px at the board's distance.
    Pose cTb = board_pose(pat, c, tilt, axis, roll);
    bool inside = false;
    for (int it = 0; it < 40 && !inside; ++it) {
      // The overshoot over the image's edges, the worst over the cameras (all have cam's size).
      double lo_u = 1e9, hi_u = -1e9, lo_v = 1e9, hi_v = -1e9;
      for (const BoardCamera* k : cams)
        for (const Vec3& X : outline) {
          const Vec2 px = k->distort(k->project_ideal(cTb * X));
          lo_u = std::min(lo_u, px.x()), hi_u = std::max(hi_u, px.x()), lo_v = std::min(lo_v, px.y()), hi_v = std::max(hi_v, px.y());
        }
      const double W = cam.width - 1 - margin, H = cam.height - 1 - margin;
      if (hi_u - lo_u > W - margin || hi_v - lo_v > H - margin) break;  // cannot fit at this distance and tilt
      const double du = lo_u < margin ? margin - lo_u : (hi_u > W ? W - hi_u : 0.0);
      const double dv = lo_v < margin ? margin - lo_v : (hi_v > H ? H - hi_v : 0.0);
      if (du == 0 && dv == 0) inside = true;
      // 1.2 x the overshoot (the lens compresses the image's rim), never past the fit.
      c += Vec3(1.2 * du / cam.fx * z, 1.2 * dv / cam.fy * z, 0) + Vec3(du > 0 ? 0.05 : du < 0 ? -0.05 : 0, dv > 0 ? 0.05 : dv < 0 ? -0.05 : 0, 0);
      cTb = board_pose(pat, c, tilt, axis, roll);
    }
    if (!inside) continue;
    BoardRenderOptions o = opt;
    o.seed = opt.seed * 1000003u + seed * 7919u + unsigned(out.size());
    BoardView v = render_board(pat, cam, cTb, o);
    if (!v.all_inside) continue;
    out.push_back({std::move(v), cTb});
  }
  return out;
}

/// A capture plan that weighs the image's corners: a 4 x 3 grid spanning the image (its four corners among
/// them), then each corner twice more, 20 positions for edge_to_edge_views.
inline std::vector<Vec2> corner_weighted_positions() {
  std::vector<Vec2> p;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) p.emplace_back(i / 3.0, j / 2.0);
  for (int r = 0; r < 2; ++r)
    for (const Vec2& c : {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}) p.push_back(c);
  return p;
}

/// Index map of the board's 180 deg turn (a symmetry of every pattern; detectors may report either).
inline std::vector<int> half_turn(const BoardSpec& s) {
  std::vector<int> m;
  for (int j = 0; j < s.rows; ++j)
    for (int i = 0; i < s.cols; ++i) {
      const int o = (s.rows - 1 - j) * s.cols + (s.cols - 1 - i);
      if (s.kind == BoardKind::squares)
        for (int c = 0; c < 4; ++c) m.push_back(4 * o + (c + 2) % 4);
      else
        m.push_back(o);
    }
  return m;
}

/// The true points in the order of `found`: as they are or half-turned, whichever fits.
inline std::vector<Vec2> truth_in_found_order(const BoardSpec& s, const std::vector<cv::Point2f>& found,
                                              const std::vector<Vec2>& truth) {
  const std::vector<int> turn = half_turn(s);
  double straight = 0, turned = 0;
  for (size_t k = 0; k < found.size() && k < truth.size(); ++k) {
    const Vec2 p(found[k].x, found[k].y);
    straight += (p - truth[k]).norm(), turned += (p - truth[size_t(turn[k])]).norm();
  }
  if (straight <= turned) return truth;
  std::vector<Vec2> out(truth.size());
  for (size_t k = 0; k < truth.size(); ++k) out[k] = truth[size_t(turn[k])];
  return out;
}

/// Mean error of detected points against truth along the direction from (cx, cy), px (> 0: outward), each
/// view's points matched as they are or half-turned (truth_in_found_order). Adds to `sum` and `count`.
inline void add_radial_errors(const BoardSpec& s, const std::vector<cv::Point2f>& found, const std::vector<Vec2>& truth,
                              const Vec2& centre_px, double& sum, int& count) {
  const std::vector<Vec2> t = truth_in_found_order(s, found, truth);
  for (size_t k = 0; k < found.size() && k < t.size(); ++k) {
    const Vec2 r = t[k] - centre_px;
    if (r.norm() < 1) continue;
    sum += (Vec2(found[k].x, found[k].y) - t[k]).dot(r.normalized()), ++count;
  }
}

/// Errors of detected points against truth, px, under the identity or the half turn, whichever fits.
inline std::vector<double> corner_errors(const BoardSpec& s, const std::vector<cv::Point2f>& found,
                                         const std::vector<Vec2>& truth) {
  std::vector<double> best;
  double best_sum = 1e300;
  std::vector<int> id(truth.size());
  for (size_t k = 0; k < id.size(); ++k) id[k] = int(k);
  for (const auto& m : {id, half_turn(s)}) {
    std::vector<double> e;
    double sum = 0;
    for (size_t k = 0; k < found.size() && k < m.size(); ++k) {
      const Vec2& t = truth[size_t(m[k])];
      e.push_back(std::hypot(found[k].x - t.x(), found[k].y - t.y()));
      sum += e.back();
    }
    if (sum < best_sum) best_sum = sum, best = e;
  }
  return best;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// The best rigid motion (no scale) of the points `got` onto `truth` (Eigen::umeyama): a recovered camera
/// frame turned and shifted against the true one, which a hand-eye calibration would absorb.
inline Pose best_rigid_motion(const std::vector<Vec3>& got, const std::vector<Vec3>& truth) {
  Eigen::Matrix3Xd a(3, long(got.size())), b(3, long(got.size()));
  for (size_t i = 0; i < got.size(); ++i) a.col(long(i)) = got[i], b.col(long(i)) = truth[i];
  Pose T;
  T.matrix() = Eigen::umeyama(a, b, false);
  return T;
}

}  // namespace humanpt::calib::testing
