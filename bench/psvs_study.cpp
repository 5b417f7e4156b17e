// bench_calibration psvs: the PSVS calibration's TOB triangulation against the true model's, by capture plan and
// number of pairs (docs/calibration.md). Rendered square-grid pairs through PsvsModel's two virtual cameras
// (the rig of test_stereo: 1280 x 1024, au 1400, b 100 mm; blur 0.8, noise 2), calibrate_stereo, psvs.yaml read
// back, then 24 rendered complex TOB scenes at 550-650 mm detected and triangulated with the true and the
// recovered model: median point error ratio in the camera frame and after the best rigid motion.
#include "../core/camera_calibration/tests/board_scenes.hpp"

#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/camera_calibration/psvs_uncertainty.hpp>
#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/camera_calibration/through_lens.hpp>
#include <humanpt/config.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace humanpt;
using namespace humanpt::calib;
using namespace humanpt::calib::testing;

namespace {

struct Outcome {
  int pairs = 0;
  double du0R = 0, dv0R = 0, du0L = 0, dv0L = 0, sd_cx = 0;
  double med_true = 0, med_rec = 0, med_rigid = 0;
  double corner_med_px = 0, corner_radial_px = 0;  // both views' corners against truth: median, mean outward
  double corner_rms_px = 0, fit_rms_px = 0;         // their RMS, and the PSVS fit's residual RMS (both 2-D, px)
  // RMS point error with the recovered model over the true one's, and that ratio as the calibration's
  // covariance predicts it (psvs_point_covariance at each true point, added to the true model's error).
  double rms_ratio = 0, predicted_ratio = 0;
};

// The recovered model's TOB triangulation against the true model's (24 rendered complex scenes).
Outcome evaluate(const PsvsModel& model, const StereoResult& s) {
  Outcome o;
  o.pairs = s.pairs;
  o.fit_rms_px = s.psvs.fitted ? s.psvs.rms_px : s.rms_px;
  const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
  const PsvsParams q = PsvsParams::from_config(Config::from_string(psvs_yaml(s, SplitterSpec{}, m), "psvs.yaml").section("psvs"));
  const PsvsParams& t = model.params();
  o.du0R = q.u0R - t.u0R, o.dv0R = q.v0R - t.v0R, o.du0L = q.u0L - t.u0L, o.dv0L = q.v0L - t.v0L;
  o.sd_cx = s.right.sd[2];
  const PsvsModel back(q);
  const TobLayout layout;
  TobDetector with_truth(model, layout, DetectorParams{}), with_recovered(back, layout, DetectorParams{});
  std::vector<double> d_true, d_rec;
  std::vector<Vec3> p_rec, p_truth;
  double cal2 = 0;
  int n_cal = 0;
  for (int i = 0; i < 24; ++i) {
    const Scene sc = make_scene(SceneCondition::Nominal, model, layout, RenderOptions{}, 606, i);
    cv::Mat img;
    PsvsRenderer(model, sc.render).render(sc.discs, img, 0);
    const Detection a = with_truth.detect(img), b = with_recovered.detect(img);
    with_truth.reset_tracking(), with_recovered.reset_tracking();
    if (!a.complete() || !b.complete()) continue;
    for (int k = 0; k < 3; ++k) {
      d_true.push_back((a.pairs[size_t(k)].point_mm - sc.discs[size_t(a.pairs[size_t(k)].label)].centre_mm).norm());
      const Vec3& X = sc.discs[size_t(b.pairs[size_t(k)].label)].centre_mm;
      d_rec.push_back((b.pairs[size_t(k)].point_mm - X).norm());
      p_rec.push_back(b.pairs[size_t(k)].point_mm), p_truth.push_back(X);
      if (s.psvs.covariance.empty()) continue;
      if (const auto S = psvs_point_covariance(q, s.psvs.covariance, X)) cal2 += S->trace(), ++n_cal;
    }
  }
  // The best rigid motion of the recovered camera frame onto the true one.
  const Pose M = best_rigid_motion(p_rec, p_truth);
  std::vector<double> d_rot;
  for (size_t i = 0; i < p_rec.size(); ++i) d_rot.push_back((M * p_rec[i] - p_truth[i]).norm());
  o.med_true = median(d_true), o.med_rec = median(d_rec), o.med_rigid = median(d_rot);
  double t2 = 0, r2 = 0;
  for (size_t i = 0; i < d_true.size(); ++i) t2 += d_true[i] * d_true[i], r2 += d_rec[i] * d_rec[i];
  if (t2 > 0) {
    o.rms_ratio = std::sqrt(r2 / t2);
    if (n_cal) o.predicted_ratio = std::sqrt(1 + (cal2 / n_cal) / (t2 / double(d_true.size())));
  }
  return o;
}

// One calibration from `n` rendered pairs: as it was (one detection) and with the detection through the lens.
std::pair<Outcome, Outcome> run_one(const PsvsModel& model, bool edges, int n, unsigned seed, int lens_passes, int cols,
                                    int rows) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = cols, spec.rows = rows, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera rc = BoardCamera::psvs_view(model, false), lc = BoardCamera::psvs_view(model, true);
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  const auto views = edges ? edge_to_edge_views(spec, rc, n, ro, seed, 750, {lc}) : calibration_views(spec, rc, n, ro, seed, 750);
  std::vector<ViewObservation> right, left;
  std::vector<cv::Mat> right_images, left_images;
  std::vector<std::vector<Vec2>> right_truth, left_truth;
  const BoardPattern pat = pattern_of(spec);
  for (size_t i = 0; i < views.size(); ++i) {
    const BoardView lv = render_board(pat, lc, views[i].cTb, ro);
    if (!lv.all_inside) continue;
    const BoardDetection dr = detect_board(views[i].view.image, spec), dl = detect_board(lv.image, spec);
    if (!dr.found || !dl.found) continue;
    right.push_back({"r" + std::to_string(i), spec.object_points(), dr.image_px, ""});
    left.push_back({"l" + std::to_string(i), spec.object_points(), dl.image_px, ""});
    right_images.push_back(views[i].view.image), left_images.push_back(lv.image);
    right_truth.push_back(views[i].view.feature_px), left_truth.push_back(lv.feature_px);
  }
  const cv::Size size(rc.width, rc.height);
  auto corner_figures = [&](Outcome& o) {
    std::vector<double> e;
    double radial = 0;
    int n = 0;
    for (int side = 0; side < 2; ++side)
      for (size_t k = 0; k < right.size(); ++k) {
        const auto& found = side ? left[k].image_px : right[k].image_px;
        const auto& truth = side ? left_truth[k] : right_truth[k];
        for (double v : corner_errors(spec, found, truth)) e.push_back(v);
        add_radial_errors(spec, found, truth, Vec2((side ? lc : rc).cx, (side ? lc : rc).cy), radial, n);
      }
    o.corner_med_px = median(e), o.corner_radial_px = n ? radial / n : 0;
    double e2 = 0;
    for (double v : e) e2 += v * v;
    o.corner_rms_px = e.empty() ? 0 : std::sqrt(e2 / double(e.size()));
  };
  Outcome before = evaluate(model, calibrate_stereo(right, left, size));
  corner_figures(before);
  if (lens_passes == 0) return {before, before};  // the same calibration twice
  LensPassOptions lp;
  lp.max_passes = lens_passes;
  const StereoResult s = calibrate_stereo_through_lens(
      right, left, [&](size_t k) { return right_images[k]; }, [&](size_t k) { return left_images[k]; }, spec, size, {}, lp);
  Outcome after = evaluate(model, s);
  corner_figures(after);
  return {before, after};
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stoi(item));
  return v;
}

}  // namespace

int run_psvs_study(int argc, char** argv) {
  CLI::App app{"bench_calibration psvs: TOB triangulation of the calibrated PSVS by capture plan and number of pairs"};
  std::string pairs_text = "16,24,32", plans_text = "middle,edges";
  int seeds = 3, first_seed = 1;
  app.add_option("--pairs", pairs_text, "comma-separated numbers of board pairs");
  app.add_option("--plans", plans_text, "middle (the test's plan before), edges (the docs' plan)");
  app.add_option("--seeds", seeds, "calibrations per case (each from new views)");
  app.add_option("--first-seed", first_seed, "the first seed (seeds first-seed .. first-seed + seeds - 1)");
  std::string lens_text;
  app.add_option("--lens", lens_text, "the real camera's lens k1,k2,p1,p2,k3 (default none), e.g. -0.25,0.08,0.0005,-0.0005,0");
  int lens_passes = 2;
  std::string board_text = "7x5";
  app.add_option("--board", board_text, "the square grid, COLSxROWS squares of 20 mm at a 30 mm pitch (default 7x5)");
  app.add_option("--lens-passes", lens_passes, "detection passes through the calibrated lenses (calibrate-psvs --lens-passes)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int cols = 0, rows = 0;
  if (std::sscanf(board_text.c_str(), "%dx%d", &cols, &rows) != 2 || cols < 2 || rows < 2) {
    std::fprintf(stderr, "--board: expected COLSxROWS, e.g. 12x9\n");
    return 2;
  }
  PsvsParams params;
  {
    std::stringstream ss(lens_text);
    std::string item;
    while (std::getline(ss, item, ',')) params.distortion.push_back(std::stod(item));
    if (!params.distortion.empty() && params.distortion.size() != 5) {
      std::fprintf(stderr, "--lens: expected 5 numbers k1,k2,p1,p2,k3\n");
      return 2;
    }
  }
  const PsvsModel model{params};
  if (!params.distortion.empty())
    std::printf("the real camera's lens: k1 %g k2 %g p1 %g p2 %g k3 %g\n", params.distortion[0], params.distortion[1],
                params.distortion[2], params.distortion[3], params.distortion[4]);
  std::printf("PSVS calibration from rendered %d x %d square-grid pairs (1280 x 1024, au 1400, b 100 mm, board at 640-860 mm),"
              " then 24 rendered TOB scenes at 550-650 mm through the detector\n", cols, rows);
  std::printf("%7s %6s %5s %4s %6s %8s %8s %8s %8s %7s %9s %9s %7s %9s %7s %7s %7s\n", "plan", "pairs", "seed", "pass", "used", "du0R",
              "dv0R", "du0L", "dv0L", "SD_cx", "true_mm", "rec_mm", "ratio", "rigid_mm", "ratio", "rms_r", "pred");
  std::printf("  (rms_r: RMS point error over the true model's; pred: that ratio as the calibration's covariance predicts it;\n"
              "   then each row's corners against truth, both views: median error, mean outward error and RMS error, and the\n"
              "   PSVS fit's residual RMS, px)\n");
  std::stringstream plans(plans_text);
  std::string plan;
  while (std::getline(plans, plan, ',')) {
    for (int n : parse_list(pairs_text)) {
      double sum_ratio[2] = {}, worst[2] = {}, sum_rigid[2] = {};
      for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
        const auto both = run_one(model, plan == "edges", n, unsigned(20 + seed), lens_passes, cols, rows);
        for (int k = 0; k < 2; ++k) {
          const Outcome& o = k ? both.second : both.first;
          const double ratio = o.med_rec / o.med_true, rigid = o.med_rigid / o.med_true;
          sum_ratio[k] += ratio, sum_rigid[k] += rigid, worst[k] = std::max(worst[k], ratio);
          std::printf("%7s %6d %5d %4d %6d %+8.3f %+8.3f %+8.3f %+8.3f %7.3f %9.4f %9.4f %7.2f %9.4f %7.2f %7.2f %7.2f %7.4f %+8.4f %7.4f %7.4f\n",
                      plan.c_str(), n, seed, k ? lens_passes : 0, o.pairs, o.du0R, o.dv0R, o.du0L, o.dv0L, o.sd_cx, o.med_true,
                      o.med_rec, ratio, o.med_rigid, rigid, o.rms_ratio, o.predicted_ratio, o.corner_med_px,
                      o.corner_radial_px, o.corner_rms_px, o.fit_rms_px);
        }
      }
      for (int k = 0; k < 2; ++k)
        std::printf("  %s, %d pairs, %s: ratio to the true model mean %.2f, worst %.2f (target 1.2); after the rigid motion"
                    " mean %.2f\n", plan.c_str(), n, k ? "detection through the lens" : "as it was (one detection)",
                    sum_ratio[k] / seeds, worst[k], sum_rigid[k] / seeds);
    }
  }
  return 0;
}
