// Zhang + Ceres calibration against rendered truth (board_render), and its outlier handling.
#include "board_scenes.hpp"

#include <humanpt/camera_calibration/through_lens.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace humanpt::calib {
namespace {

using namespace testing;

CameraModel truth_model(const BoardCamera& c) {
  CameraModel m;
  m.width = c.width, m.height = c.height;
  m.fx = c.fx, m.fy = c.fy, m.cx = c.cx, m.cy = c.cy;
  for (size_t k = 0; k < 5; ++k) m.dist[k] = c.distortion[k];
  return m;
}

std::vector<ViewObservation> detect_all(const BoardSpec& spec, const std::vector<RenderedView>& views) {
  std::vector<ViewObservation> obs;
  for (size_t i = 0; i < views.size(); ++i) {
    const BoardDetection d = detect_board(views[i].view.image, spec);
    EXPECT_TRUE(d.found) << "view " << i << ": " << d.reason;
    if (!d.found) continue;
    obs.push_back({"view" + std::to_string(i), spec.object_points(), d.image_px});
  }
  return obs;
}

// Ten rendered 9 x 6 chessboard views (noise 1, blur 0.7), found: the outlier tests' data.
std::vector<ViewObservation> ten_chessboard_views(const BoardCamera& cam) {
  BoardSpec spec;
  spec.kind = BoardKind::chessboard, spec.cols = 9, spec.rows = 6, spec.square_mm = 25;
  BoardRenderOptions ro;
  ro.noise_sigma = 1.0, ro.blur_sigma_px = 0.7;
  return detect_all(spec, calibration_views(spec, cam, 10, ro, 9));
}

struct Case {
  BoardSpec spec;
  const char* name;
};

class RenderedCalibration : public ::testing::TestWithParam<int> {};

// Mean error of detected corners against truth along the direction from (cx, cy), px (> 0: outward).
double mean_radial_error_px(const BoardSpec& spec, const std::vector<ViewObservation>& obs, const std::vector<RenderedView>& views,
                            const BoardCamera& cam) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < obs.size(); ++i) add_radial_errors(spec, obs[i].image_px, views[i].view.feature_px, Vec2(cam.cx, cam.cy), sum, n);
  return n ? sum / n : 0;
}

// 20 rendered views (blur 0.8, noise sigma 2) on the capture plan of docs/calibration.md, the boards found
// and calibrated with calibrate-camera's pipeline (detection repeated through the calibrated lens).
struct PlanCalibration {
  std::vector<RenderedView> views;
  std::vector<ViewObservation> first, last;  ///< the first detection's points and the last pass's
  LensPassSummary passes;
  CalibrationResult result;
};
PlanCalibration calibrate_on_the_plan(const BoardSpec& spec, unsigned render_seed, unsigned plan_seed,
                                      const std::vector<Vec2>& positions = {}) {
  const BoardCamera cam = test_camera();
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.seed = render_seed;
  PlanCalibration c;
  c.views = edge_to_edge_views(spec, cam, 20, ro, plan_seed, 520, {}, positions);
  EXPECT_EQ(c.views.size(), 20u);
  c.first = detect_all(spec, c.views);
  EXPECT_EQ(c.first.size(), c.views.size());
  c.last = c.first;
  c.result = calibrate_camera_through_lens(c.last, [&](size_t k) { return c.views[k].view.image; }, spec,
                                           cv::Size(cam.width, cam.height), {}, {}, &c.passes);
  return c;
}

// The targets, 20 views, noise sigma 2, the capture plan of docs/calibration.md (edge_to_edge_views)
// and calibrate-camera's pipeline (a second detection through the calibrated lens): fx, fy within 0.1 %,
// cx, cy within 0.3 px (both boards); the largest projection error of the recovered model over the image
// below 0.1 px is not reached on this plan (its information: docs/calibration.md, "Not done"; the 12 x 9 board
// on the corners plan below reaches it): asserted below 0.3 / 0.5 px, printed. Every parameter within 4 SD.
TEST_P(RenderedCalibration, RecoversTheTruthWithinTheTargets) {
  BoardSpec spec;
  if (GetParam() == 1) spec.kind = BoardKind::chessboard, spec.cols = 9, spec.rows = 6, spec.square_mm = 25;
  else spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  const PlanCalibration c = calibrate_on_the_plan(spec, 11, 5);
  ASSERT_EQ(c.last.size(), 20u);
  const auto& views = c.views;
  const auto& obs = c.last;
  const LensPassSummary& passes = c.passes;
  const CalibrationResult& r = c.result;
  std::vector<double> err_before, err_after;
  for (size_t i = 0; i < obs.size(); ++i) {
    for (double e : corner_errors(spec, c.first[i].image_px, views[i].view.feature_px)) err_before.push_back(e);
    for (double e : corner_errors(spec, obs[i].image_px, views[i].view.feature_px)) err_after.push_back(e);
  }
  std::printf("corners: median error %.4f px, mean radial %+.4f px as found; %.4f, %+.4f px through the lens\n",
              median(err_before), mean_radial_error_px(spec, c.first, views, cam), median(err_after),
              mean_radial_error_px(spec, obs, views, cam));
  EXPECT_GE(passes.passes, 1);
  EXPECT_EQ(passes.kept_first, 0);
  const CameraModel t = truth_model(cam);
  const bool squares = spec.kind == BoardKind::squares;
  EXPECT_GE(r.used_views(), squares ? 20 : 19);
  for (size_t i = 0; i < r.views.size(); ++i) {
    const auto e = corner_errors(spec, obs[i].image_px, views[i].view.feature_px);
    if (!r.views[i].used || *std::max_element(e.begin(), e.end()) > 0.5)
      std::printf("  view %zu: rms %.3f px, largest corner error %.2f px %s\n", i, r.views[i].rms_px,
                  *std::max_element(e.begin(), e.end()), r.views[i].reason.c_str());
  }
  EXPECT_NEAR(r.camera.fx / t.fx, 1.0, 1e-3);
  EXPECT_NEAR(r.camera.fy / t.fy, 1.0, 1e-3);
  EXPECT_NEAR(r.camera.cx, t.cx, 0.3);
  EXPECT_NEAR(r.camera.cy, t.cy, 0.3);
  const double max_err = max_projection_difference_px(t, r.camera, 8.0);
  EXPECT_LT(max_err, squares ? 0.3 : 0.5);
  const double est[9] = {r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.camera.dist[0], r.camera.dist[1],
                         r.camera.dist[2], r.camera.dist[3], r.camera.dist[4]};
  const double tru[9] = {t.fx, t.fy, t.cx, t.cy, t.dist[0], t.dist[1], t.dist[2], t.dist[3], t.dist[4]};
  for (int k = 0; k < 9; ++k) {
    EXPECT_GT(r.sd[size_t(k)], 0) << kParameterNames[size_t(k)];
    std::printf("  %s: error %.3g, sd %.3g\n", kParameterNames[size_t(k)], est[k] - tru[k], r.sd[size_t(k)]);
    EXPECT_LT(std::abs(est[k] - tru[k]), 4 * r.sd[size_t(k)]) << kParameterNames[size_t(k)];
    // The covariance camera.yaml carries: its diagonal the SDs, symmetric, correlations within +-1.
    EXPECT_NEAR(std::sqrt(r.covariance[size_t(k * 9 + k)]), r.sd[size_t(k)], 1e-9 * r.sd[size_t(k)]) << kParameterNames[size_t(k)];
    for (int j = 0; j < 9; ++j) {
      EXPECT_NEAR(r.covariance[size_t(k * 9 + j)], r.covariance[size_t(j * 9 + k)], 1e-12 * r.sd[size_t(k)] * r.sd[size_t(j)]);
      EXPECT_LE(std::abs(r.covariance[size_t(k * 9 + j)]), r.sd[size_t(k)] * r.sd[size_t(j)] * (1 + 1e-9));
    }
  }
  const CalibrationResult& f = passes.first;
  std::printf("%s: rms %.3f px, fx %+.3f%% fy %+.3f%% cx %+.3f cy %+.3f px, max projection error %.4f px (first detection: "
              "fx %+.3f%% fy %+.3f%% cx %+.3f cy %+.3f px, %.4f px)\n", to_string(spec.kind), r.rms_px,
              100 * (r.camera.fx / t.fx - 1), 100 * (r.camera.fy / t.fy - 1), r.camera.cx - t.cx, r.camera.cy - t.cy, max_err,
              100 * (f.camera.fx / t.fx - 1), 100 * (f.camera.fy / t.fy - 1), f.camera.cx - t.cx, f.camera.cy - t.cy,
              max_projection_difference_px(t, f.camera, 8.0));
  const CrossValidation xv = cross_validate(obs, r, cv::Size(cam.width, cam.height));
  ASSERT_TRUE(xv.done) << xv.reason;
  EXPECT_GE(xv.views_a, 9);
  std::printf("  cross-validation: halves differ by at most %.3f px (median %.3f)\n", xv.max_difference_px,
              xv.median_difference_px);
  EXPECT_LT(xv.max_difference_px, squares ? 1.0 : 2.0);
}
INSTANTIATE_TEST_SUITE_P(Boards, RenderedCalibration, ::testing::Values(0, 1));

// Every rendered-board target at once, on the plan docs/calibration.md section 2 gives for the best
// calibration: a 12 x 9 square grid, 20 views weighted to the image's corners (corner_weighted_positions),
// calibrate-camera's pipeline. The largest projection error over the image below 0.1 px (bench_calibration
// --plans corners-12x9: 20 of 20 seeds, session 10), fx, fy within 0.1 %, cx, cy within 0.3 px, every
// parameter within 4 SD.
TEST(CornersPlan, ATwelveByNineBoardMeetsEveryTarget) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 12, spec.rows = 9, spec.square_mm = 20, spec.pitch_mm = 30;
  const PlanCalibration c = calibrate_on_the_plan(spec, 11, 105, corner_weighted_positions());
  ASSERT_EQ(c.last.size(), 20u);
  const CalibrationResult& r = c.result;
  EXPECT_EQ(r.used_views(), 20);
  const CameraModel t = truth_model(test_camera());
  const double max_err = max_projection_difference_px(t, r.camera, 8.0);
  std::printf("12 x 9 on the corners plan: fx %+.4f%% fy %+.4f%% cx %+.3f cy %+.3f px, largest projection error %.4f px "
              "(first detection %.4f px), predicted %.4f px\n", 100 * (r.camera.fx / t.fx - 1), 100 * (r.camera.fy / t.fy - 1),
              r.camera.cx - t.cx, r.camera.cy - t.cy, max_err, max_projection_difference_px(t, c.passes.first.camera, 8.0),
              projection_uncertainty(r.camera, r.covariance).max_px);
  EXPECT_LT(max_err, 0.1);
  EXPECT_NEAR(r.camera.fx / t.fx, 1.0, 1e-3);
  EXPECT_NEAR(r.camera.fy / t.fy, 1.0, 1e-3);
  EXPECT_NEAR(r.camera.cx, t.cx, 0.3);
  EXPECT_NEAR(r.camera.cy, t.cy, 0.3);
  const double est[9] = {r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.camera.dist[0], r.camera.dist[1],
                         r.camera.dist[2], r.camera.dist[3], r.camera.dist[4]};
  const double tru[9] = {t.fx, t.fy, t.cx, t.cy, t.dist[0], t.dist[1], t.dist[2], t.dist[3], t.dist[4]};
  for (int k = 0; k < 9; ++k) EXPECT_LT(std::abs(est[k] - tru[k]), 4 * r.sd[size_t(k)]) << kParameterNames[size_t(k)];
}

// The square grid's straight-edge fits put its corners outward on edges the lens bends (0.013-0.015 px on
// average, bench_calibration); the second detection, on the images remapped through the first calibration's
// lens, removes that bias (rendered truth), and the fx error with it.
TEST(ThroughLens, SecondPassRemovesTheOutwardCornerBias) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  const PlanCalibration c = calibrate_on_the_plan(spec, 3, 8);
  ASSERT_EQ(c.last.size(), 20u);
  const double before = mean_radial_error_px(spec, c.first, c.views, cam);
  const double after = mean_radial_error_px(spec, c.last, c.views, cam);
  const LensPassSummary& passes = c.passes;
  const CalibrationResult& r = c.result;
  std::printf("mean radial corner error: %+.4f px as found, %+.4f px through the lens (%d passes, changes %.4f px); "
              "fx error %+.4f %% -> %+.4f %%\n", before, after, passes.passes, passes.change_px.front(),
              100 * (passes.first.camera.fx / cam.fx - 1), 100 * (r.camera.fx / cam.fx - 1));
  EXPECT_GT(before, 0.008);
  EXPECT_LT(std::abs(after), 0.3 * before);
  EXPECT_EQ(passes.kept_first, 0);
}

// A board in the image's corner: on the same-size ideal image a barrel lens's corner lies outside it; the
// remap's canvas holds the whole field, so the board is found, its corners back at the measured pixels.
TEST(ThroughLens, FindsABoardInTheImagesCornerAtTheMeasuredPixels) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.seed = 4;
  const auto views = edge_to_edge_views(spec, cam, 4, ro, 6, 520, {}, {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)});
  ASSERT_EQ(views.size(), 4u);
  const CameraModel t = truth_model(cam);
  for (size_t i = 0; i < views.size(); ++i) {
    const BoardDetection d = detect_board_through_lens(views[i].view.image, spec, t);
    ASSERT_TRUE(d.found) << "corner view " << i << ": " << d.reason;
    const auto e = corner_errors(spec, d.image_px, views[i].view.feature_px);
    const BoardDetection raw = detect_board(views[i].view.image, spec);
    ASSERT_TRUE(raw.found) << "corner view " << i << ": " << raw.reason;
    const auto e_raw = corner_errors(spec, raw.image_px, views[i].view.feature_px);
    std::printf("corner view %zu: corner error median %.4f px, largest %.3f px through the lens; %.4f, %.3f px as it is\n", i,
                median(e), *std::max_element(e.begin(), e.end()), median(e_raw), *std::max_element(e_raw.begin(), e_raw.end()));
    EXPECT_LT(median(e), 0.08) << "corner view " << i;
    EXPECT_LT(*std::max_element(e.begin(), e.end()), 0.3) << "corner view " << i;
  }
}

TEST(Calibration, RejectsAViewWithMisdetectedPointsAndSaysWhy) {
  const BoardCamera cam = test_camera();
  auto obs = ten_chessboard_views(cam);
  ASSERT_EQ(obs.size(), 10u);
  for (size_t j = 0; j < obs[3].image_px.size(); j += 3) obs[3].image_px[j].x += 4.0f;  // a bad detection
  const CalibrationResult r = calibrate_camera(obs, cv::Size(cam.width, cam.height));
  EXPECT_FALSE(r.views[3].used);
  EXPECT_NE(r.views[3].reason.find("RMS"), std::string::npos) << r.views[3].reason;
  EXPECT_GT(r.views[3].rms_px, 1.0);
  EXPECT_EQ(r.used_views(), 9);
  EXPECT_NEAR(r.camera.fx / cam.fx, 1.0, 1e-2);  // 10 chessboard views: the point here is the rejection
}

// Two misfound corners, 2 px off, in a view of 54 points: the view's RMS (about 0.4 px) stays below its
// limit (0.5 px), so the view rule keeps them. The point rule leaves out those two points and no other, and
// the result is the calibration of the same views with the two points taken out by hand.
TEST(Calibration, LeavesOutAFewMisfoundPointsThatTheViewsRmsHides) {
  const BoardCamera cam = test_camera();
  auto obs = ten_chessboard_views(cam);
  ASSERT_EQ(obs.size(), 10u);
  const cv::Size size(cam.width, cam.height);
  for (int j : {20, 30}) obs[5].image_px[size_t(j)] += cv::Point2f(1.6f, -1.2f);  // 2 px
  std::vector<ViewObservation> by_hand = obs;
  for (int j : {30, 20}) {
    by_hand[5].object_mm.erase(by_hand[5].object_mm.begin() + j);
    by_hand[5].image_px.erase(by_hand[5].image_px.begin() + j);
  }
  CalibrationOptions rms_only;
  rms_only.reject_point_factor = 1e9;
  const CalibrationResult kept = calibrate_camera(obs, size, rms_only);
  ASSERT_TRUE(kept.views[5].used) << "the view RMS rule alone already rejects it: " << kept.views[5].reason;
  const CalibrationResult r = calibrate_camera(obs, size);
  EXPECT_EQ(r.used_views(), 10);
  EXPECT_EQ(r.views[5].left_out, (std::vector<int>{20, 30}));
  for (size_t i = 0; i < r.views.size(); ++i)
    if (i != 5) EXPECT_TRUE(r.views[i].left_out.empty()) << "view " << i << " lost a good point";
  for (const auto& c : r.residuals) EXPECT_FALSE(c.view == 5 && (c.point == 20 || c.point == 30));
  EXPECT_EQ(r.residuals.size(), 10u * 54u - 2u);
  const CalibrationResult clean = calibrate_camera(by_hand, size);
  EXPECT_NEAR(r.camera.fx, clean.camera.fx, 1e-6);
  EXPECT_NEAR(r.camera.cx, clean.camera.cx, 1e-6);
  EXPECT_NEAR(r.camera.dist[0], clean.camera.dist[0], 1e-9);
  EXPECT_GT(std::abs(kept.camera.cx - clean.camera.cx), 1e-3) << "the two points made no difference to leave out";
}

// A board misfound as a whole (every 8th point 1.3 px off: 7 of 54, more than 10 %, while the view's RMS,
// about 0.47 px, stays below its limit): the view is rejected, and says so.
TEST(Calibration, RejectsAViewWithManyPointsFarFromTheModel) {
  const BoardCamera cam = test_camera();
  auto obs = ten_chessboard_views(cam);
  ASSERT_EQ(obs.size(), 10u);
  for (size_t j = 0; j < obs[2].image_px.size(); j += 8) obs[2].image_px[j].y += 1.3f;
  const CalibrationResult r = calibrate_camera(obs, cv::Size(cam.width, cam.height));
  EXPECT_FALSE(r.views[2].used);
  EXPECT_NE(r.views[2].reason.find("a misfound board"), std::string::npos) << r.views[2].reason;
  EXPECT_EQ(r.used_views(), 9);
}

TEST(Calibration, TooFewViewsSaysHowManyAndWhatToCapture) {
  BoardSpec spec;
  spec.kind = BoardKind::chessboard, spec.cols = 9, spec.rows = 6, spec.square_mm = 25;
  const BoardCamera cam = test_camera();
  const auto obs = detect_all(spec, calibration_views(spec, cam, 3, BoardRenderOptions{}, 2));
  try {
    calibrate_camera(obs, cv::Size(cam.width, cam.height));
    FAIL() << "calibrated from 3 views";
  } catch (const TooFewViews& e) {
    EXPECT_EQ(e.usable, 3);
    EXPECT_NE(std::string(e.what()).find("3 usable views, at least 4 needed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("capture"), std::string::npos);
  }
}

TEST(CameraModel, UnprojectInvertsProject) {
  const CameraModel m = truth_model(test_camera());
  for (double u : {0.0, 200.0, 799.0})
    for (double v : {0.0, 300.0, 599.0}) {
      const cv::Point2d ray = m.unproject({u, v});
      const cv::Point2d q = m.project_normalised(ray.x, ray.y);
      EXPECT_NEAR(q.x, u, 1e-9);
      EXPECT_NEAR(q.y, v, 1e-9);
    }
  CameraModel shifted = m;
  shifted.cx += 0.5;
  EXPECT_NEAR(max_projection_difference_px(m, shifted), 0.5, 1e-9);
  // A principal point shift is nearly a rotation of the camera frame: the fitted rotation takes most of it.
  EXPECT_LT(max_projection_difference_px(m, shifted, 8.0, nullptr, true), 0.25);
  CameraModel same = m;
  EXPECT_LT(max_projection_difference_px(m, same, 8.0, nullptr, true), 1e-9);
}

// The projection's covariance against a finite-difference Jacobian of the model: every parameter moved alone
// by a small step, the projection's change squared, weighted by that parameter's variance (a diagonal
// covariance), plus one correlated pair (fx with k1) to check the cross terms.
TEST(ProjectionUncertainty, IsTheModelsJacobianThroughTheCovariance) {
  const CameraModel m = truth_model(test_camera());
  const double sd[9] = {0.8, 0.7, 0.3, 0.25, 2e-3, 4e-3, 1e-4, 1.2e-4, 3e-3};
  auto moved = [&](int k, double h) {
    CameraModel c = m;
    double* p[9] = {&c.fx, &c.fy, &c.cx, &c.cy, &c.dist[0], &c.dist[1], &c.dist[2], &c.dist[3], &c.dist[4]};
    *p[k] += h;
    return c;
  };
  for (const cv::Point2d px : {cv::Point2d(0, 0), cv::Point2d(400, 300), cv::Point2d(799, 150), cv::Point2d(120, 599)}) {
    const cv::Point2d ray = m.unproject(px);
    double J[2][9];
    for (int k = 0; k < 9; ++k) {
      const double h = 1e-6 * std::max(1.0, std::abs(sd[k]) * 1e3);
      const cv::Point2d a = moved(k, h).project_normalised(ray.x, ray.y), b = moved(k, -h).project_normalised(ray.x, ray.y);
      J[0][k] = (a.x - b.x) / (2 * h), J[1][k] = (a.y - b.y) / (2 * h);
    }
    std::array<double, 81> cov{};
    for (int k = 0; k < 9; ++k) cov[size_t(k * 9 + k)] = sd[k] * sd[k];
    const double rho = 0.6;  // fx and k1 correlated
    cov[0 * 9 + 4] = cov[4 * 9 + 0] = rho * sd[0] * sd[4];
    double want[2][2] = {};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int a = 0; a < 9; ++a)
          for (int b = 0; b < 9; ++b) want[i][j] += J[i][a] * cov[size_t(a * 9 + b)] * J[j][b];
    const auto S = projection_covariance(m, cov, px);
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        EXPECT_NEAR(S[size_t(2 * i + j)], want[i][j], 1e-6 * (want[0][0] + want[1][1])) << px << " " << i << j;
  }
  // The principal point alone: its SD everywhere.
  std::array<double, 81> cxy{};
  cxy[2 * 9 + 2] = 0.09, cxy[3 * 9 + 3] = 0.04;
  const ProjectionUncertainty u = projection_uncertainty(m, cxy, 50.0);
  EXPECT_NEAR(u.max_px, std::sqrt(0.13), 1e-12);
  EXPECT_NEAR(u.median_px, std::sqrt(0.13), 1e-12);
  EXPECT_EQ(u.grid_px.size(), size_t(u.cols * u.rows));
}

// A lens that folds back: k1 = -0.5 alone maps radius r to r (1 - r^2 / 2), which grows up to r = sqrt(2/3) and
// falls beyond; no ray reaches a distorted radius above sqrt(2/3) (1 - 1/3) = 0.5443, 272.2 px at fx = fy = 500.
// Pixels inside that circle have a ray, those outside none, and the uncertainty's folded share is the image's
// area outside it (counted on the same grid).
TEST(CameraModel, AFoldedLensHasNoRayBeyondTheFold) {
  CameraModel m;
  m.width = 800, m.height = 600, m.fx = m.fy = 500, m.cx = 399.5, m.cy = 299.5, m.dist = {-0.5, 0, 0, 0, 0};
  const double fold_px = 500 * std::sqrt(2.0 / 3.0) * (1 - 1.0 / 3.0);
  for (double a : {0.0, 0.7, 2.0, 4.0}) {
    const cv::Point2d dir(std::cos(a), std::sin(a));
    const auto in = m.unproject_valid({m.cx + (fold_px - 3) * dir.x, m.cy + (fold_px - 3) * dir.y});
    ASSERT_TRUE(in) << a;
    EXPECT_LT(std::hypot(in->x, in->y), std::sqrt(2.0 / 3.0)) << a;  // on the rising branch
    EXPECT_FALSE(m.unproject_valid({m.cx + (fold_px + 3) * dir.x, m.cy + (fold_px + 3) * dir.y})) << a;
  }
  std::array<double, 81> cov{};
  cov[2 * 9 + 2] = cov[3 * 9 + 3] = 0.01;
  const ProjectionUncertainty u = projection_uncertainty(m, cov, 8.0);
  int outside = 0, n = 0;
  for (double v = 0; v <= 599; v += 8)
    for (double x = 0; x <= 799; x += 8, ++n) outside += std::hypot(x - m.cx, v - m.cy) > fold_px;
  EXPECT_NEAR(u.folded_fraction, double(outside) / n, 0.01);
  EXPECT_GT(u.folded_fraction, 0.2);
  EXPECT_NEAR(u.max_px, std::sqrt(0.02), 1e-9);  // the valid part: the principal point's SD
  // The comparison of two models leaves the folded pixels out: a model against itself differs by nothing.
  EXPECT_LT(max_projection_difference_px(m, m), 1e-6);
  // A lens that does not fold: every pixel has its ray.
  EXPECT_EQ(projection_uncertainty(truth_model(test_camera()), cov).folded_fraction, 0.0);
}

// What the reported uncertainty promises, checked by repetition: 30 calibrations of the same 20 views (the
// docs' plan) from the true corners plus independent Gaussian noise of 0.05 px; at the image's centre, an
// edge and its corners, the RMS of the distance between where each calibration and the true camera put the
// same ray agrees with the RMS that projection_uncertainty predicts from each calibration's covariance.
TEST(ProjectionUncertainty, AgreesWithTheSpreadOfRepeatedCalibrations) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.seed = 2;
  const auto views = edge_to_edge_views(spec, cam, 20, ro, 5, 520);
  ASSERT_EQ(views.size(), 20u);
  const CameraModel t = truth_model(cam);
  const std::vector<cv::Point2d> where = {{400, 300}, {0, 0}, {799, 599}, {799, 0}, {400, 0}};
  std::vector<double> actual2(where.size()), predicted2(where.size());
  std::mt19937 rng(17);
  std::normal_distribution<float> noise(0.f, 0.05f);
  const int trials = 30;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<ViewObservation> obs;
    for (size_t i = 0; i < views.size(); ++i) {
      std::vector<cv::Point2f> px;
      for (const Vec2& p : views[i].view.feature_px) px.emplace_back(float(p.x()) + noise(rng), float(p.y()) + noise(rng));
      obs.push_back({"v" + std::to_string(i), spec.object_points(), px});
    }
    const CalibrationResult r = calibrate_camera(obs, cv::Size(cam.width, cam.height));
    ASSERT_EQ(r.used_views(), 20);
    for (size_t k = 0; k < where.size(); ++k) {
      const cv::Point2d ray = t.unproject(where[k]);
      const cv::Point2d q = r.camera.project_normalised(ray.x, ray.y);
      actual2[k] += (q.x - where[k].x) * (q.x - where[k].x) + (q.y - where[k].y) * (q.y - where[k].y);
      const auto S = projection_covariance(r.camera, r.covariance, where[k]);
      predicted2[k] += S[0] + S[3];
    }
  }
  for (size_t k = 0; k < where.size(); ++k) {
    const double actual = std::sqrt(actual2[k] / trials), predicted = std::sqrt(predicted2[k] / trials);
    std::printf("  at (%.0f, %.0f): RMS projection error %.4f px over %d calibrations, predicted %.4f px (ratio %.2f)\n",
                where[k].x, where[k].y, actual, trials, predicted, actual / predicted);
    // 30 trials of a 2-D error: the RMS is known to about 10 %; the bounds are 3-4 of those.
    EXPECT_GT(actual / predicted, 0.7) << where[k];
    EXPECT_LT(actual / predicted, 1.4) << where[k];
  }
}

}  // namespace
}  // namespace humanpt::calib
