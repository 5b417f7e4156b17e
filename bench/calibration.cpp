// bench_calibration: the camera calibration's figures on rendered truth (docs/calibration.md).
//  1. Over --seeds calibrations of --views rendered square-grid views (blur 0.8 px, noise sigma 2): the errors
//     of fx fy cx cy against truth, the largest projection error over the image, and the ratio of the actual
//     errors' RMS to the reported SDs per parameter (1 when the SDs are right).
//  2. Speed: the paper's square-grid detector against findChessboardCornersSB on a chessboard with the same
//     corner count (140) in the same 800 x 600 camera at the same pose, and against findChessboardCorners.
#include "../core/camera_calibration/tests/board_scenes.hpp"

#include <humanpt/camera_calibration/square_grid.hpp>
#include <humanpt/camera_calibration/through_lens.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <CLI/CLI.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace humanpt;
using namespace humanpt::calib;
using namespace humanpt::calib::testing;

namespace {

double time_us(const std::function<void()>& f, int reps) {
  f();  // warm up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) f();
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
}

// A capture plan: the board and where its views go.
struct Plan {
  std::string name;
  int cols = 7, rows = 5;  // squares, 20 mm, pitch 30 mm
  double z_mm = 520;
  bool edges = true, corners = false, oracle = false;
  bool chessboard = false;  // cols x rows inner corners of chess_square_mm, instead of the square grid
  double chess_square_mm = 25;
};

Plan plan_named(const std::string& name, double oracle_sigma) {
  Plan p;
  p.name = name;
  if (name == "middle") p.edges = false;
  else if (name == "edges") {
  } else if (name == "edges-10x7") p.cols = 10, p.rows = 7;
  else if (name == "edges-near") p.z_mm = 420;
  else if (name == "corners") p.corners = true;
  else if (name == "corners-10x7") p.corners = true, p.cols = 10, p.rows = 7;
  else if (name == "corners-12x9") p.corners = true, p.cols = 12, p.rows = 9;
  else if (name == "edges-chess") p.chessboard = true, p.cols = 9, p.rows = 6;
  else if (name == "edges-chess-small") p.chessboard = true, p.cols = 13, p.rows = 9, p.chess_square_mm = 17;
  else if (name == "edges-oracle") p.oracle = oracle_sigma > 0;
  else throw std::invalid_argument("--plans: unknown plan '" + name + "'");
  return p;
}

// One pipeline's figures over the seeds.
struct Figures {
  double sum_z2[9] = {};
  std::vector<double> maxproj, maxproj_rot, corner_err, fx_err, c_err, rms, predicted;
  Vec2 corner_bias = Vec2::Zero();
  double radial_bias = 0;
  int done = 0, n_corner = 0, within_c = 0, far = 0;

  void add_corners(const BoardSpec& spec, const std::vector<cv::Point2f>& found, const std::vector<Vec2>& truth, const BoardCamera& cam) {
    const std::vector<Vec2> t = truth_in_found_order(spec, found, truth);
    for (size_t k = 0; k < t.size() && k < found.size(); ++k) {
      const Vec2 err(found[k].x - t[k].x(), found[k].y - t[k].y());
      corner_err.push_back(err.norm());
      corner_bias += err;
      far += err.norm() > 0.3;
    }
    add_radial_errors(spec, found, truth, Vec2(cam.cx, cam.cy), radial_bias, n_corner);
  }
  // Returns the row's text.
  std::string add_result(const CalibrationResult& r, const double truth[9], const CameraModel& t) {
    const double est[9] = {r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.camera.dist[0], r.camera.dist[1],
                           r.camera.dist[2], r.camera.dist[3], r.camera.dist[4]};
    for (int k = 0; k < 9; ++k) sum_z2[k] += std::pow((est[k] - truth[k]) / r.sd[size_t(k)], 2);
    maxproj.push_back(max_projection_difference_px(t, r.camera));
    // mrcal's comparison: after the small rotation that best aligns the two camera frames (a cx, cy error is
    // mostly such a rotation, absorbed downstream by the extrinsics / hand-eye).
    maxproj_rot.push_back(max_projection_difference_px(t, r.camera, 8.0, nullptr, true));
    // What the result's own covariance predicts for that figure (projection_uncertainty: RMS px per ray).
    predicted.push_back(projection_uncertainty(r.camera, r.covariance).max_px);
    fx_err.push_back(std::max(std::abs(est[0] / truth[0] - 1), std::abs(est[1] / truth[1] - 1)));
    c_err.push_back(std::max(std::abs(est[2] - truth[2]), std::abs(est[3] - truth[3])));
    rms.push_back(r.rms_px);
    within_c += c_err.back() <= 0.3;
    ++done;
    char buf[200];
    std::snprintf(buf, sizeof buf, "%6d %+9.4f %+9.4f %+8.3f %+8.3f %9.4f %9.4f %9.4f %7.4f", r.used_views(),
                  100 * (est[0] / truth[0] - 1), 100 * (est[1] / truth[1] - 1), est[2] - truth[2], est[3] - truth[3],
                  maxproj.back(), maxproj_rot.back(), predicted.back(), r.rms_px);
    return buf;
  }
  void print(const std::string& label) const {
    if (!done) return;
    std::vector<double> mp = maxproj, mr = maxproj_rot;
    std::sort(mp.begin(), mp.end());
    std::sort(mr.begin(), mr.end());
    std::printf("  %s: fx, fy error median %.4f %%, worst %.4f %% (target 0.1); cx, cy within 0.3 px in %d of %d, median %.3f,"
                " worst %.3f px; RMS median %.4f px\n", label.c_str(), 100 * median(fx_err),
                100 * *std::max_element(fx_err.begin(), fx_err.end()), within_c, done, median(c_err),
                *std::max_element(c_err.begin(), c_err.end()), median(rms));
    std::printf("    largest projection error over the image: median %.4f px, worst %.4f px (target 0.1); below 0.1 in %d of %d\n",
                mp[mp.size() / 2], mp.back(), int(std::count_if(mp.begin(), mp.end(), [](double v) { return v < 0.1; })), done);
    std::printf("    after the best-fitting rotation of the camera frame (mrcal's projection difference): median %.4f px,"
                " worst %.4f px\n", mr[mr.size() / 2], mr.back());
    std::vector<double> ratio;
    for (size_t k = 0; k < maxproj.size(); ++k) ratio.push_back(maxproj[k] / predicted[k]);
    std::printf("    predicted by each result's covariance (largest RMS projection uncertainty over the image): median %.4f px,"
                " worst %.4f px; actual largest error / predicted: median %.2f, range %.2f-%.2f\n", median(predicted),
                *std::max_element(predicted.begin(), predicted.end()), median(ratio),
                *std::min_element(ratio.begin(), ratio.end()), *std::max_element(ratio.begin(), ratio.end()));
    std::printf("    corner error against truth: median %.4f px over %d corners, mean (%+.4f, %+.4f) px, mean radial"
                " (outward from cx, cy) %+.4f px; %d corners off by more than 0.3 px\n", median(corner_err), n_corner,
                corner_bias.x() / n_corner, corner_bias.y() / n_corner, radial_bias / n_corner, far);
    std::printf("    RMS(actual error / reported SD) over %d calibrations (1 = SDs right; target 0.5-2):", done);
    for (int k = 0; k < 9; ++k) std::printf(" %s %.2f", kParameterNames[size_t(k)], std::sqrt(sum_z2[k] / done));
    std::printf("\n");
  }
};

}  // namespace

int run_handeye_bench(int argc, char** argv);  // handeye.cpp
int run_corner_study(int argc, char** argv);   // corner_study.cpp
int run_psvs_study(int argc, char** argv);     // psvs_study.cpp

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "handeye") return run_handeye_bench(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "corners") return run_corner_study(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "psvs") return run_psvs_study(argc - 1, argv + 1);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows in a redirected log
  CLI::App app{"bench_calibration: camera calibration accuracy, SD calibration and detector speed"};
  int seeds = 20, n_views = 20, reps = 20;
  app.add_option("--seeds", seeds, "calibrations (each from new views)");
  app.add_option("--views", n_views, "views per calibration");
  app.add_option("--reps", reps, "repetitions of each timed detection");
  double background = 110, spread = 0.8;
  app.add_option("--spread", spread, "board centres over this middle fraction of the image");
  app.add_option("--background", background, "grey beyond the board in the speed test");
  std::string plans_text = "middle,edges";
  app.add_option("--plans", plans_text, "capture plans: middle (the former), edges (the docs'), edges-10x7, edges-near, corners, corners-10x7, corners-12x9, edges-chess, edges-chess-small");
  int lens_passes = 2;
  app.add_option("--lens-passes", lens_passes, "detection passes through the calibrated lens (calibrate-camera's default)");
  double oracle_sigma = 0;
  app.add_option("--oracle-sigma", oracle_sigma,
                 "also calibrate from the true corners plus this Gaussian noise (px), the detector left out");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors are 2 (docs/cli.md), not CLI11's codes
  }

  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  const double truth[9] = {cam.fx, cam.fy, cam.cx, cam.cy, cam.distortion[0], cam.distortion[1], cam.distortion[2],
                           cam.distortion[3], cam.distortion[4]};
  CameraModel t;
  t.width = cam.width, t.height = cam.height, t.fx = cam.fx, t.fy = cam.fy, t.cx = cam.cx, t.cy = cam.cy;
  for (size_t k = 0; k < 5; ++k) t.dist[k] = cam.distortion[k];

  std::printf("1. %d calibrations, %d square-grid views each (squares of 20 mm, pitch 30 mm; 800 x 600, blur 0.8 px,"
              " noise sigma 2), the capture plans on the same seeds; each calibrated as it was (detection on the images as"
              " they are) and with the detection repeated through the calibrated lens (%d pass(es), the default now):\n"
              "   middle: 7 x 5 board centres on a jittered 5 x 4 grid over the middle %.0f %% of the image (the bench before)\n"
              "   edges:  7 x 5, the 5 x 4 grid spans the whole image, the outer boards against its edges and corners (the docs' plan)\n"
              "   edges-10x7: the same with a 10 x 7 board; edges-near: 7 x 5 at 420 mm instead of 520\n"
              "   corners: 7 x 5, a 4 x 3 grid spanning the image and every corner twice more; corners-10x7, corners-12x9: with a 10 x 7, 12 x 9 board\n"
              "   edges-chess: the edges plan with a 9 x 6 chessboard (inner corners) of 25 mm squares;"
              " edges-chess-small: 13 x 9 of 17 mm (about the same size, corners nearer its edge)\n",
              seeds, n_views, lens_passes, 100 * spread);
  std::vector<Plan> plans;
  {
    std::stringstream ss(plans_text);
    std::string item;
    try {
      while (std::getline(ss, item, ',')) plans.push_back(plan_named(item, oracle_sigma));
      if (oracle_sigma > 0) plans.push_back(plan_named("edges-oracle", oracle_sigma));
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
  }
  LensPassOptions lp;
  lp.max_passes = lens_passes;
  for (const Plan& plan : plans) {
    BoardSpec spec;
    spec.kind = BoardKind::squares, spec.cols = plan.cols, spec.rows = plan.rows, spec.square_mm = 20, spec.pitch_mm = 30;
    if (plan.chessboard) spec.kind = BoardKind::chessboard, spec.square_mm = plan.chess_square_mm, spec.pitch_mm = 0;
    std::mt19937 oracle_rng(7);
    std::normal_distribution<float> oracle_noise(0.f, float(oracle_sigma));
    std::printf("\n  plan %s (%d x %d %s at %.0f mm)\n", plan.name.c_str(), plan.cols, plan.rows,
                plan.chessboard ? "inner corners" : "squares", plan.z_mm);
    std::printf("%5s %4s %6s %9s %9s %8s %8s %9s %9s %9s %7s %8s %7s\n", "seed", "pass", "views", "fx_%", "fy_%", "cx_px", "cy_px",
                "maxproj", "maxproj_r", "predicted", "rms", "corners", "t_s");
    Figures as_is, through;
    std::vector<int> corners_seen;
    for (int seed = 1; seed <= seeds; ++seed) {
      BoardRenderOptions ro;
      ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.seed = unsigned(seed);
      const auto views = !plan.edges ? calibration_views(spec, cam, n_views, ro, unsigned(100 + seed), plan.z_mm, spread)
                         : edge_to_edge_views(spec, cam, n_views, ro, unsigned(100 + seed), plan.z_mm, {},
                                              plan.corners ? corner_weighted_positions() : std::vector<Vec2>{});
      std::vector<ViewObservation> obs;
      std::vector<size_t> index;  // obs -> views
      // The image's four corner regions (60 x 60 px) holding a board point, over the set.
      bool corner_seen[4] = {};
      for (size_t i = 0; i < views.size(); ++i) {
        BoardDetection d = detect_board(views[i].view.image, spec);
        if (plan.oracle) {  // the truth plus noise: what an unbiased detector of that noise would give
          d.found = true, d.image_px.clear();
          for (const Vec2& p : views[i].view.feature_px)
            d.image_px.emplace_back(float(p.x()) + oracle_noise(oracle_rng), float(p.y()) + oracle_noise(oracle_rng));
        }
        if (!d.found) continue;
        obs.push_back({"v" + std::to_string(i), spec.object_points(), d.image_px, ""});
        index.push_back(i);
        as_is.add_corners(spec, d.image_px, views[i].view.feature_px, cam);
        for (const Vec2& p : views[i].view.feature_px) {
          const bool left = p.x() < 60, right = p.x() > cam.width - 61, top = p.y() < 60, bottom = p.y() > cam.height - 61;
          corner_seen[0] |= left && top, corner_seen[1] |= right && top, corner_seen[2] |= right && bottom,
              corner_seen[3] |= left && bottom;
        }
      }
      const int seen = corner_seen[0] + corner_seen[1] + corner_seen[2] + corner_seen[3];
      corners_seen.push_back(seen);
      try {
        auto t0 = std::chrono::steady_clock::now();
        const CalibrationResult r = calibrate_camera(obs, cv::Size(cam.width, cam.height));
        const double t_first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%5d %4d %s %8d %7.2f\n", seed, 0, as_is.add_result(r, truth, t).c_str(), seen, t_first);
        if (plan.oracle) continue;  // no image behind the oracle's corners
        t0 = std::chrono::steady_clock::now();
        LensPassSummary sum;
        const CalibrationResult r2 = calibrate_camera_through_lens(
            obs, [&](size_t k) { return views[index[k]].view.image; }, spec, cv::Size(cam.width, cam.height), {}, lp, &sum);
        const double t_all = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        for (size_t k = 0; k < obs.size(); ++k) through.add_corners(spec, obs[k].image_px, views[index[k]].view.feature_px, cam);
        std::printf("%5d %4d %s %8d %7.2f  (change per pass:", seed, sum.passes, through.add_result(r2, truth, t).c_str(), seen, t_all);
        for (double c : sum.change_px) std::printf(" %.4f", c);
        std::printf(" px; kept %d)\n", sum.kept_first);
      } catch (const std::exception& e) {
        std::printf("%5d calibration failed: %s\n", seed, e.what());
      }
    }
    std::printf("  plan %s: image corners (60 x 60 px) holding a board point, of 4: seeds with 3 or 4: %d of %zu\n",
                plan.name.c_str(), int(std::count_if(corners_seen.begin(), corners_seen.end(), [](int c) { return c >= 3; })),
                corners_seen.size());
    as_is.print("plan " + plan.name + ", as it was (one detection)");
    through.print("plan " + plan.name + ", detection through the lens");
  }

  std::printf("\n2. detection speed, 800 x 600, board tilted 35 deg, 140 corners, blur 0.8, noise 2, background grey %.0f"
              " (%d reps)\n", background, reps);
  BoardSpec chess;
  chess.kind = BoardKind::chessboard, chess.cols = 14, chess.rows = 10, chess.square_mm = 15;
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.background_grey = background;
  const BoardPattern sp = pattern_of(spec), cp = pattern_of(chess);
  const cv::Mat sq_img = render_board(sp, cam, board_pose(sp, Vec3(0, 0, 520), 35, 30, 5), ro).image;
  const cv::Mat cb_img = render_board(cp, cam, board_pose(cp, Vec3(0, 0, 520), 35, 30, 5), ro).image;
  SquareGridOptions so;
  so.cols = 7, so.rows = 5, so.pitch_over_side = 1.5;
  bool ok_sq = false, ok_sb = false, ok_cl = false;
  const double t_sq = time_us([&] { ok_sq = detect_square_grid(sq_img, so).found; }, reps);
  std::vector<cv::Point2f> pts;
  const double t_sb = time_us([&] { ok_sb = cv::findChessboardCornersSB(cb_img, {14, 10}, pts, 0); }, reps);
  const double t_sb_acc = time_us([&] { ok_sb = detect_board(cb_img, chess).found; }, reps);
  const double t_cl = time_us([&] {
    ok_cl = cv::findChessboardCorners(cb_img, {14, 10}, pts, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (ok_cl) cv::cornerSubPix(cb_img, pts, {5, 5}, {-1, -1}, {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001});
  }, reps);
  std::printf("  square grid (paper)                         %9.0f us  found %d\n", t_sq, ok_sq);
  std::printf("  findChessboardCornersSB (default flags)     %9.0f us  found %d  (%.1fx the square grid)\n", t_sb, ok_sb, t_sb / t_sq);
  std::printf("  detect_board (SB exhaustive + fitted cornerSubPix) %4.0f us  (%.1fx)\n", t_sb_acc, t_sb_acc / t_sq);
  std::printf("  findChessboardCorners + cornerSubPix        %9.0f us  found %d  (%.1fx)\n", t_cl, ok_cl, t_cl / t_sq);
  return 0;
}
