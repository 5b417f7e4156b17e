// The PSVS's two virtual cameras: rendered pairs through PsvsModel's virtual cameras (truth: O1 - O2, a
// rotated left camera), psvs.yaml read back by PsvsParams::from_config, and OpenCV's stereo sample photographs
// against cv::stereoCalibrate on the same corners.
#include "board_scenes.hpp"

#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>
#include <humanpt/camera_calibration/psvs_uncertainty.hpp>
#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/config.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <tuple>
#include <filesystem>
#include <unistd.h>

namespace humanpt::calib {
namespace {

using namespace testing;

struct Pairs {
  std::vector<ViewObservation> right, left;
};

Pairs render_pairs(const PsvsModel& model, const Mat3& left_axes, int n, int cols = 7, int rows = 5) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = cols, spec.rows = rows, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera right_cam = BoardCamera::psvs_view(model, false);
  BoardCamera left_cam = BoardCamera::psvs_view(model, true);
  left_cam.axes = left_axes;
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  // Placed for the right camera at 750 mm: the square grid then fills about a third of the 1280 px image.
  const auto views = calibration_views(spec, right_cam, n, ro, 21, 750);
  Pairs p;
  const BoardPattern pat = pattern_of(spec);
  for (size_t i = 0; i < views.size(); ++i) {
    const BoardView lv = render_board(pat, left_cam, views[i].cTb, ro);
    if (!lv.all_inside) continue;
    const BoardDetection dr = detect_board(views[i].view.image, spec), dl = detect_board(lv.image, spec);
    EXPECT_TRUE(dr.found && dl.found) << i << ": " << dr.reason << " / " << dl.reason;
    if (!dr.found || !dl.found) continue;
    p.right.push_back({"r" + std::to_string(i), spec.object_points(), dr.image_px, ""});
    p.left.push_back({"l" + std::to_string(i), spec.object_points(), dl.image_px, ""});
  }
  return p;
}

PsvsParams rig() {
  PsvsParams p;  // the defaults: 1280 x 1024, au 1400, b 100 mm, d 1 mm, n 1.5, omega1 45 deg; no distortion
  return p;
}

// The plan docs/calibration.md section 4 gives: 32 pairs of a 10 x 7 square grid (29-30 of them keep the
// board whole in both views).
TEST(PsvsCalibration, RecoversTheVirtualCamerasAndTheirOffset) {
  const PsvsModel model(rig());
  const Pairs p = render_pairs(model, Mat3::Identity(), 32, 10, 7);
  ASSERT_GE(p.right.size(), 28u);
  const StereoResult s = calibrate_stereo(p.right, p.left, cv::Size(1280, 1024));
  const Vec3 T_true = model.right_centre() - model.left_centre();  // (b + m, 0, -l)
  std::printf("T = (%.4f, %.4f, %.4f) mm, truth (%.4f, %.4f, %.4f), SD (%.4f, %.4f, %.4f); rms %.3f px\n", s.T_mm[0],
              s.T_mm[1], s.T_mm[2], T_true.x(), T_true.y(), T_true.z(), s.sd[3], s.sd[4], s.sd[5], s.rms_px);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.T_mm[k], T_true[k], std::max(4 * s.sd[size_t(3 + k)], 0.05)) << k;
  cv::Vec3d rvec;
  cv::Rodrigues(s.R, rvec);
  EXPECT_LT(cv::norm(rvec) * 180 / M_PI, 0.02);
  EXPECT_NEAR(s.right.camera.fx, 1400, 1.4);
  EXPECT_NEAR(s.left.camera.cx, rig().u0L, 0.5);
  const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
  EXPECT_TRUE(m.parallel_model_holds) << m.vertical_disparity_px;

  // psvs.yaml is a psvs section that the model reads as it is.
  const std::string text = psvs_yaml(s, SplitterSpec{}, m);
  const Config cfg = Config::from_string(text, "psvs.yaml");
  const PsvsParams q = PsvsParams::from_config(cfg.section("psvs"));
  q.validate();
  EXPECT_NEAR(q.b_mm, 100.0, std::max(4 * s.sd[3], 0.05));
  EXPECT_NEAR(q.u0R, rig().u0R, 0.5);
  // Its SDs beside it (psvs_sd, what calibrate-cell's cross-check weighs by): the one-lens fit's covariance.
  ASSERT_EQ(s.psvs.covariance.size(), size_t(PsvsLensFit::kParams * PsvsLensFit::kParams));
  const ConfigNode sd = cfg.section("psvs_sd");
  ASSERT_TRUE(sd.defined()) << text;
  const auto cov = [&](int k) { return std::sqrt(s.psvs.covariance[size_t(k * PsvsLensFit::kParams + k)]); };
  EXPECT_NEAR(sd.require<double>("au"), cov(0), 1e-6 * cov(0));
  EXPECT_NEAR(sd.require<double>("v0R"), cov(3), 1e-6 * cov(3));
  EXPECT_NEAR(sd.require<double>("au_left"), cov(4), 1e-6 * cov(4));
  EXPECT_NEAR(sd.require<double>("u0L"), cov(6), 1e-6 * cov(6));
  EXPECT_NEAR(sd.require<double>("b"), cov(16), 1e-6 * cov(16));
  std::printf("psvs_sd: au %.4f px, u0L %.4f px, b %.5f mm; b - truth %+.5f mm\n", sd.require<double>("au"), sd.require<double>("u0L"),
              sd.require<double>("b"), q.b_mm - 100.0);
  EXPECT_LT(std::abs(q.b_mm - 100.0), 4 * sd.require<double>("b"));
  // And through a run config's `psvs: {from: psvs.yaml}` (relative to the config's folder).
  const auto dir = std::filesystem::temp_directory_path() / ("humanpt_psvs_from_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "cal");
  write_file_atomic((dir / "cal" / "psvs.yaml").string(), text);
  write_file_atomic((dir / "run.yaml").string(), "psvs:\n  from: cal/psvs.yaml\n");
  const PsvsParams via = PsvsParams::from_config(Config::load((dir / "run.yaml").string()).section("psvs"));
  EXPECT_DOUBLE_EQ(via.au, q.au);
  EXPECT_DOUBLE_EQ(via.b_mm, q.b_mm);
  EXPECT_EQ(via.distortion.size(), 5u);
  write_file_atomic((dir / "bad.yaml").string(), "psvs:\n  from: cal/psvs.yaml\n  au: 3\n");
  EXPECT_THROW(PsvsParams::from_config(Config::load((dir / "bad.yaml").string()).section("psvs")), ConfigError);
  write_file_atomic((dir / "missing.yaml").string(), "psvs:\n  from: cal/nothing.yaml\n");
  try {
    PsvsParams::from_config(Config::load((dir / "missing.yaml").string()).section("psvs"));
    FAIL() << "a missing psvs.from file accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing.yaml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  const PsvsModel back(q);
  // The recovered model triangulates TOB points at 600 mm nearly as well as the true one: blob centres from the
  // true model with 0.05 px noise, triangulated (ML) by both; the recovered model first undistorts with its lens.
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> e_true, e_rec;
  for (int i = 0; i < 400; ++i) {
    const Vec3 X(60 * U(rng), 50 * U(rng), 600 + 20 * U(rng));
    const auto sp = model.project(X);
    ASSERT_TRUE(sp);
    StereoPoint meas{sp->right + Vec2(noise(rng), noise(rng)), sp->left + Vec2(noise(rng), noise(rng))};
    const auto a = model.triangulate_ml(meas);
    const auto b = back.triangulate_ml(StereoPoint{back.undistort(meas.right), back.undistort(meas.left)});
    ASSERT_TRUE(a && b);
    e_true.push_back((*a - X).norm());
    e_rec.push_back((*b - X).norm());
  }
  const double med_true = median(e_true), med_rec = median(e_rec);
  std::printf("TOB points at 600 mm, 0.05 px noise: median error true model %.4f mm, recovered %.4f mm (%.2fx)\n",
              med_true, med_rec, med_rec / med_true);
  EXPECT_LE(med_rec, 1.2 * med_true);
  // Through rendered complex images and the TOB detector: TOB scenes at 550-650 mm drawn by the true model,
  // detected and triangulated with the true model and with the recovered one.
  {
    const TobLayout layout;
    TobDetector with_truth(model, layout, DetectorParams{}), with_recovered(back, layout, DetectorParams{});
    std::vector<double> d_true, d_rec;
    double dz_rec = 0, dz_true = 0;
    std::vector<Vec3> p_rec, p_truth;
    for (int i = 0; i < 24; ++i) {
      const Scene sc = make_scene(SceneCondition::Nominal, model, layout, RenderOptions{}, 606, i);
      cv::Mat img;
      PsvsRenderer(model, sc.render).render(sc.discs, img, 0);
      const Detection a = with_truth.detect(img), b = with_recovered.detect(img);
      with_truth.reset_tracking(), with_recovered.reset_tracking();
      ASSERT_TRUE(a.complete() && b.complete()) << "scene " << i << ": " << a.error << " / " << b.error;
      for (int k = 0; k < 3; ++k) {
        const Vec3& X = sc.discs[size_t(a.pairs[size_t(k)].label)].centre_mm;
        d_true.push_back((a.pairs[size_t(k)].point_mm - X).norm());
        d_rec.push_back((b.pairs[size_t(k)].point_mm - sc.discs[size_t(b.pairs[size_t(k)].label)].centre_mm).norm());
        dz_true += (a.pairs[size_t(k)].point_mm - X).z() / 72;
        p_rec.push_back(b.pairs[size_t(k)].point_mm), p_truth.push_back(sc.discs[size_t(b.pairs[size_t(k)].label)].centre_mm);
        dz_rec += (b.pairs[size_t(k)].point_mm - sc.discs[size_t(b.pairs[size_t(k)].label)].centre_mm).z() / 72;
      }
    }
    // The recovered camera frame may be turned and shifted slightly against the true one (a principal point
    // error is mostly such a turn; the hand-eye calibration, which ties the frame to the flange, absorbs any
    // rigid motion of it): the error after the best rigid motion (Kabsch) over all 72 points of the 24 scenes.
    const Pose M = best_rigid_motion(p_rec, p_truth);
    std::vector<double> d_rot;
    for (size_t i = 0; i < p_rec.size(); ++i) d_rot.push_back((M * p_rec[i] - p_truth[i]).norm());
    std::printf("rendered TOB scenes through the detector: median point error true model %.4f mm, recovered %.4f mm"
                " (%.2fx); mean depth error %+.4f / %+.4f mm; after the best rigid motion of the camera frame (%.4f deg, %.4f mm) %.4f mm"
                " (%.2fx)\n", median(d_true), median(d_rec), median(d_rec) / median(d_true), dz_true, dz_rec,
                rad2deg(Eigen::AngleAxisd(M.linear()).angle()), M.translation().norm(), median(d_rot), median(d_rot) / median(d_true));
    // The target in the camera frame itself: the detector's centres are so good (0.035 mm) that the
    // principal points must be right within a few hundredths of a px, which this plan gives (bench_calibration
    // psvs --board 10x7: 0.94-1.13x over 4 seeds); after the rigid motion a hand-eye absorbs, better still.
    EXPECT_LE(median(d_rec), 1.2 * median(d_true));
    EXPECT_LE(median(d_rot), 1.2 * median(d_true));
    // The scenes' mean depth error beyond the true model's (the detector's own, which the blob noise leaves
    // over 72 points) is the calibration's: within 3 SD of what its covariance gives along the axis there.
    const TriangulationUncertainty u = psvs_triangulation_uncertainty(q, s.psvs.covariance, 600);
    ASSERT_TRUE(u.computed);
    ASSERT_TRUE(u.centre_ok);
    std::printf("mean depth error %+.4f mm beyond the true model's, the calibration's SD along the axis at 600 mm %.4f mm\n",
                dz_rec - dz_true, u.centre_depth_mm);
    EXPECT_LT(std::abs(dz_rec - dz_true), 3 * u.centre_depth_mm);
  }
  const auto proj = back.project(Vec3(10, -20, 600));
  const auto truth = model.project(Vec3(10, -20, 600));
  ASSERT_TRUE(proj && truth);
  EXPECT_LT((proj->left - truth->left).norm(), 0.5);
  EXPECT_LT((proj->right - truth->right).norm(), 0.5);
}

TEST(PsvsCalibration, MeasuresAMisalignedMirror) {
  const PsvsModel model(rig());
  const double tilt_deg = 0.2;
  const Mat3 axes = rotation_from_vector(Vec3(deg2rad(tilt_deg), 0, 0));
  const Pairs p = render_pairs(model, axes, 16);
  ASSERT_GE(p.right.size(), 14u);
  const StereoResult s = calibrate_stereo(p.right, p.left, cv::Size(1280, 1024));
  const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
  // X_left = R X_right + T with the left axes turned by +0.2 deg about x: R = axes^T, a -0.2 deg turn.
  std::printf("mirror: measured %.4f %.4f %.4f deg (truth %.4f 0 0), SD %.4f; vertical disparity %.3f px\n", m.rx_deg,
              m.ry_deg, m.rz_deg, -tilt_deg, s.sd[0], m.vertical_disparity_px);
  EXPECT_NEAR(m.rx_deg, -tilt_deg, 0.02);
  EXPECT_NEAR(m.ry_deg, 0, 0.02);
  EXPECT_NEAR(m.rz_deg, 0, 0.02);
  EXPECT_NEAR(m.vertical_disparity_px, 1400 * std::tan(deg2rad(tilt_deg)), 1.0);
  EXPECT_FALSE(m.parallel_model_holds);  // 4.9 px against 2.5 px

  // psvs.yaml carries the measured rotation; the model read from it (the general two-view model) triangulates
  // what the misaligned rig sees nearly as well as the true misaligned model, the parallel one does not.
  const PsvsParams q =
      PsvsParams::from_config(Config::from_string(psvs_yaml(s, SplitterSpec{}, m), "psvs.yaml").section("psvs"));
  ASSERT_TRUE(q.left_rotation_deg);
  EXPECT_NEAR(q.left_rotation_deg->x(), tilt_deg, 0.02);
  EXPECT_NEAR(q.left_rotation_deg->y(), 0, 0.02);
  EXPECT_NEAR(q.left_rotation_deg->z(), 0, 0.02);
  PsvsParams truth_p = rig();
  truth_p.left_rotation_deg = Vec3(tilt_deg, 0, 0);
  PsvsParams parallel_p = q;
  parallel_p.left_rotation_deg.reset();
  const PsvsModel truth(truth_p), general(q), parallel(parallel_p);
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> e_true, e_gen, r_par;
  for (int i = 0; i < 400; ++i) {
    const Vec3 X(60 * U(rng), 50 * U(rng), 600 + 20 * U(rng));
    const auto sp = truth.project(X);
    ASSERT_TRUE(sp);
    const StereoPoint meas{sp->right + Vec2(noise(rng), noise(rng)), sp->left + Vec2(noise(rng), noise(rng))};
    const StereoPoint und{general.undistort(meas.right), general.undistort(meas.left)};
    const auto a = truth.triangulate_ml(meas), b = general.triangulate_ml(und), c = parallel.triangulate_ml(und);
    ASSERT_TRUE(a && b && c);
    e_true.push_back((*a - X).norm()), e_gen.push_back((*b - X).norm());
    r_par.push_back(parallel.reprojection_error_px(*c, und));
  }
  std::printf("misaligned rig, TOB points at 600 mm: median error true model %.4f mm, calibrated general model %.4f mm;"
              " the parallel model's residual %.2f px (row tolerance 2.5)\n", median(e_true), median(e_gen), median(r_par));
  EXPECT_LE(median(e_gen), 1.2 * median(e_true));
  EXPECT_GT(median(r_par), 2.5);  // the pairing would refuse every source
}

TEST(PsvsCalibration, OneLensForBothViewsAsThePsvsHas) {
  // A rig whose real camera has a lens (the renderer draws both views through it about the real camera's
  // centre, as PsvsModel applies it). psvs.yaml holds the PSVS's one-lens fit; the control is the right
  // view's own lens estimate, which is what psvs.yaml held before.
  PsvsParams p = rig();
  p.distortion = {-0.25, 0.08, 0.0005, -0.0005, 0.0};
  const PsvsModel model(p);
  const Pairs pr = render_pairs(model, Mat3::Identity(), 16);
  ASSERT_GE(pr.right.size(), 14u);
  StereoResult s = calibrate_stereo(pr.right, pr.left, cv::Size(1280, 1024));
  ASSERT_TRUE(s.psvs.fitted);
  const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
  auto model_of = [&](const StereoResult& r) {
    return PsvsModel(PsvsParams::from_config(Config::from_string(psvs_yaml(r, SplitterSpec{}, m), "psvs.yaml").section("psvs")));
  };
  const PsvsModel one_lens = model_of(s);
  s.psvs.fitted = false;
  const PsvsModel per_view = model_of(s);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> e_true, e_one, e_per;
  for (int i = 0; i < 400; ++i) {
    const Vec3 X(150 * U(rng), 120 * U(rng), 600 + 20 * U(rng));  // over most of the image: the lens matters
    const auto sp = model.project(X);
    ASSERT_TRUE(sp);
    const StereoPoint meas{model.distort(sp->right) + Vec2(noise(rng), noise(rng)),
                           model.distort(sp->left) + Vec2(noise(rng), noise(rng))};
    auto err = [&](const PsvsModel& mm) {
      const auto q = mm.triangulate_ml({mm.undistort(meas.right), mm.undistort(meas.left)});
      return q ? (*q - X).norm() : 1e9;
    };
    e_true.push_back(err(model)), e_one.push_back(err(one_lens)), e_per.push_back(err(per_view));
  }
  std::printf("a lens on the real camera, TOB points over the image at 600 mm: median error true model %.4f mm, "
              "one-lens fit %.4f mm (%.2fx), the right view's own lens %.4f mm (%.2fx)\n", median(e_true), median(e_one),
              median(e_one) / median(e_true), median(e_per), median(e_per) / median(e_true));
  EXPECT_LE(median(e_one), 1.2 * median(e_true));
  EXPECT_LE(median(e_one), median(e_per));
  for (int k = 0; k < 5; ++k)  // k1, k2, k3 trade against each other; p1, p2 are sharp
    EXPECT_NEAR(s.psvs.dist[size_t(k)], p.distortion[size_t(k)], k == 2 || k == 3 ? 0.0005 : 0.01) << k;
}

// Mean squared distance of `got` from `truth`, as they are and after the best rigid motion of `got`.
std::pair<double, double> mean_squared_errors(const std::vector<Vec3>& got, const std::vector<Vec3>& truth) {
  const Pose M = best_rigid_motion(got, truth);
  double a = 0, r = 0;
  for (size_t i = 0; i < got.size(); ++i)
    a += (got[i] - truth[i]).squaredNorm() / double(got.size()), r += (M * got[i] - truth[i]).squaredNorm() / double(got.size());
  return {a, r};
}

// What calibrate-psvs's uncertainty promises for the TOB, checked by repetition: 30 calibrations of the same
// 16 pairs from the true corners plus independent Gaussian noise of 0.05 px; at points at 600 mm (the right
// field both views see, its middle and four points towards its corners) the RMS distance between where each
// calibrated model (as psvs.yaml holds it) and the truth put the point, from exact blob centres, agrees with
// the RMS that psvs_point_covariance predicts from each calibration's covariance.
TEST(PsvsUncertainty, AgreesWithTheSpreadOfRepeatedCalibrations) {
  const PsvsModel model(rig());
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  const BoardCamera right_cam = BoardCamera::psvs_view(model, false), left_cam = BoardCamera::psvs_view(model, true);
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  const auto views = calibration_views(spec, right_cam, 16, ro, 21, 750);
  std::vector<std::vector<Vec2>> truth_r, truth_l;
  for (const auto& v : views) {
    const BoardView lv = render_board(pattern_of(spec), left_cam, v.cTb, ro);
    if (!lv.all_inside) continue;
    truth_r.push_back(v.view.feature_px), truth_l.push_back(lv.feature_px);
  }
  ASSERT_GE(truth_r.size(), 14u);
  const std::vector<Vec3> where = {{0, 0, 600}, {-200, -150, 600}, {200, -150, 600}, {-200, 150, 600}, {200, 150, 600}};
  for (const Vec3& X : where) ASSERT_TRUE(model.project(X)) << X.transpose();
  std::vector<double> actual2(where.size()), predicted2(where.size());
  std::mt19937 rng(23);
  std::normal_distribution<float> noise(0.f, 0.05f);
  const int trials = 30;
  PsvsParams last;
  std::vector<double> last_cov;
  double field_actual2 = 0, field_rigid_actual2 = 0, field_predicted2 = 0, field_rigid_predicted2 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<ViewObservation> r, l;
    auto observe = [&](const std::vector<Vec2>& t, const std::string& name) {
      std::vector<cv::Point2f> px;
      for (const Vec2& q : t) px.emplace_back(float(q.x()) + noise(rng), float(q.y()) + noise(rng));
      return ViewObservation{name, spec.object_points(), px, ""};
    };
    for (size_t i = 0; i < truth_r.size(); ++i)
      r.push_back(observe(truth_r[i], "r" + std::to_string(i))), l.push_back(observe(truth_l[i], "l" + std::to_string(i)));
    const StereoResult s = calibrate_stereo(r, l, cv::Size(1280, 1024));
    ASSERT_TRUE(s.psvs.fitted);
    ASSERT_EQ(s.psvs.covariance.size(), 19u * 19u);
    const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
    const PsvsParams q = PsvsParams::from_config(Config::from_string(psvs_yaml(s, SplitterSpec{}, m), "psvs.yaml").section("psvs"));
    const PsvsModel back(q);
    last = q, last_cov = s.psvs.covariance;
    // Over the field at 600 mm, as it is and after the best rigid motion (Kabsch) of the calibrated frame.
    const TriangulationUncertainty u = psvs_triangulation_uncertainty(q, s.psvs.covariance, 600, {});
    ASSERT_TRUE(u.computed);
    std::vector<Vec3> got;
    for (const Vec3& X : u.points_mm) {
      const auto sp = model.project(X);
      ASSERT_TRUE(sp);
      const auto Y = back.triangulate_ml({back.undistort(sp->right), back.undistort(sp->left)});
      ASSERT_TRUE(Y);
      got.push_back(*Y);
    }
    const auto [abs2, rigid2] = mean_squared_errors(got, u.points_mm);
    field_actual2 += abs2, field_rigid_actual2 += rigid2;
    field_predicted2 += u.rms_mm * u.rms_mm, field_rigid_predicted2 += u.rigid_rms_mm * u.rigid_rms_mm;
    for (size_t k = 0; k < where.size(); ++k) {
      const auto sp = model.project(where[k]);
      const auto X = back.triangulate_ml({back.undistort(sp->right), back.undistort(sp->left)});
      ASSERT_TRUE(X);
      actual2[k] += (*X - where[k]).squaredNorm();
      const auto S = psvs_point_covariance(q, s.psvs.covariance, where[k]);
      ASSERT_TRUE(S);
      predicted2[k] += S->trace();
    }
  }
  for (size_t k = 0; k < where.size(); ++k) {
    const double actual = std::sqrt(actual2[k] / trials), predicted = std::sqrt(predicted2[k] / trials);
    std::printf("  at (%.0f, %.0f, %.0f) mm: RMS point error %.4f mm over %d calibrations, predicted %.4f mm (ratio %.2f)\n",
                where[k].x(), where[k].y(), where[k].z(), actual, trials, predicted, actual / predicted);
    // 30 trials of a 3-D error: the RMS is known to 8-13 % (3 to 1 effective dimensions: the error is mostly
    // sideways); the bounds are 2.3-5 of those (the seeds are fixed: not flaky).
    EXPECT_GT(actual / predicted, 0.7) << k;
    EXPECT_LT(actual / predicted, 1.4) << k;
  }
  for (const auto& [what, actual2, predicted2] : {std::tuple<const char*, double, double>{"as it is", field_actual2, field_predicted2},
                                                  {"after the best rigid motion", field_rigid_actual2, field_rigid_predicted2}}) {
    const double actual = std::sqrt(actual2 / trials), predicted = std::sqrt(predicted2 / trials);
    std::printf("  over the field at 600 mm, %s: RMS point error %.4f mm, predicted %.4f mm (ratio %.2f)\n", what, actual,
                predicted, actual / predicted);
    EXPECT_GT(actual / predicted, 0.7) << what;
    EXPECT_LT(actual / predicted, 1.4) << what;
  }
  // The summary calibrate-psvs reports, on the last calibration. Consistency checks of how it is assembled
  // (the figures themselves are checked by repetition above): the middle point's prediction within the field's
  // largest, the centre's parts adding up, the noise's part in proportion to its SD, the ratio falling
  // towards 1 as the noise grows.
  const TriangulationUncertainty u = psvs_triangulation_uncertainty(last, last_cov, 600, {0.02, 0.05, 0.1});
  ASSERT_TRUE(u.computed);
  std::printf("  over the field at 600 mm (%d points): %.4f mm median, %.4f largest, %.4f at the centre (lateral %.4f,"
              " depth %.4f); expected ratio %.2f / %.2f / %.2f at 0.02 / 0.05 / 0.1 px of blob noise\n", u.points,
              u.median_mm, u.largest_mm, u.centre_mm, u.centre_lateral_mm, u.centre_depth_mm, u.ratios[0].ratio,
              u.ratios[1].ratio, u.ratios[2].ratio);
  EXPECT_GT(u.points, 40);
  const double mid = std::sqrt(psvs_point_covariance(last, last_cov, where[0])->trace());
  EXPECT_LE(mid, u.largest_mm * (1 + 1e-9));
  EXPECT_NEAR(u.centre_mm * u.centre_mm, u.centre_lateral_mm * u.centre_lateral_mm + u.centre_depth_mm * u.centre_depth_mm, 1e-12);
  EXPECT_NEAR(u.ratios[1].noise_median_mm / u.ratios[0].noise_median_mm, 2.5, 1e-6);
  EXPECT_GT(u.ratios[0].ratio, u.ratios[1].ratio);
  EXPECT_GT(u.ratios[1].ratio, u.ratios[2].ratio);
  EXPECT_GT(u.ratios[2].ratio, 1.0);
  EXPECT_FALSE(psvs_triangulation_uncertainty(last, {}, 600).computed);
  std::vector<double> broken = last_cov;
  broken[5] = NAN;
  EXPECT_FALSE(psvs_triangulation_uncertainty(last, broken, 600).computed);
  EXPECT_THROW(psvs_point_covariance(last, broken, where[0]), std::invalid_argument);
  // A model PsvsModel refuses (mirrors 6 deg out) is not computed, with the reason, and does not throw.
  PsvsParams far_out = last;
  far_out.left_rotation_deg = Vec3(6, 0, 0);
  const TriangulationUncertainty refused = psvs_triangulation_uncertainty(far_out, last_cov, 600);
  EXPECT_FALSE(refused.computed);
  EXPECT_NE(refused.reason.find("left_rotation_deg"), std::string::npos) << refused.reason;
  EXPECT_THROW(psvs_point_covariance(rig(), std::vector<double>(9), where[0]), std::invalid_argument);
}

// A rotation between the virtual cameras far below a thousandth of a degree still reaches psvs.yaml and the
// mirror check: cv::Rodrigues would return zero below 1e-5 rad, and 8e-6 rad about y (a calibration's real
// estimate on rendered pairs) moves the left view by 0.011 px, the TOB's depth by 0.03 mm at 600 mm.
TEST(PsvsCalibration, ATinyRotationBetweenTheViewsIsKept) {
  const cv::Vec3d rvec(-2.5e-6, 8.4e-6, -5.1e-7);
  StereoResult s;
  s.right.camera.width = s.left.camera.width = 1280, s.right.camera.height = s.left.camera.height = 1024;
  s.right.camera.fx = s.right.camera.fy = s.left.camera.fx = s.left.camera.fy = 1400;
  s.right.camera.cx = s.left.camera.cx = 640, s.right.camera.cy = s.left.camera.cy = 512;
  s.T_mm = cv::Vec3d(100.3, 0, -0.38);
  cv::Rodrigues(rvec, s.R);
  const cv::Vec3d back = rotation_vector(s.R);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], rvec[k], 1e-12) << k;
  const MirrorCheck m = check_mirrors(s.right.camera, s.left.camera, s.R, s.T_mm, 600, 2.5);
  EXPECT_NEAR(m.ry_deg, rad2deg(rvec[1]), 1e-9);
  const Config written = Config::from_string(psvs_yaml(s, SplitterSpec{}, m), "psvs.yaml");
  const PsvsParams q = PsvsParams::from_config(written.section("psvs"));
  EXPECT_FALSE(written.section("psvs_sd").defined());  // no SDs computed here: none written, rather than zeros
  ASSERT_TRUE(q.left_rotation_deg);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR((*q.left_rotation_deg)[k], -rad2deg(rvec[k]), 1e-9) << k;
  // And a half turn (the other end of the conversion) comes back too.
  const cv::Vec3d big(0, 0, M_PI - 1e-3);
  cv::Matx33d R;
  cv::Rodrigues(big, R);
  EXPECT_NEAR(cv::norm(rotation_vector(R) - big), 0, 1e-9);
}

TEST(PsvsCalibration, OpenCvStereoPhotographsMatchStereoCalibrate) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data";
  std::vector<std::string> rf, lf;
  for (int i = 1; i <= 14; ++i) {
    char r[32], l[32];
    std::snprintf(r, sizeof r, "/right%02d.jpg", i);
    std::snprintf(l, sizeof l, "/left%02d.jpg", i);
    if (std::filesystem::exists(dir + r) && std::filesystem::exists(dir + l)) rf.push_back(dir + r), lf.push_back(dir + l);
  }
  if (rf.size() < 10) GTEST_SKIP() << "SKIPPED: OpenCV's stereo sample images (package opencv-doc) not in " << dir;
  BoardSpec spec;
  spec.kind = BoardKind::chessboard, spec.cols = 9, spec.rows = 6, spec.square_mm = 25;
  // The corners as OpenCV's stereo sample finds them (findChessboardCorners + cornerSubPix), for both.
  cv::Size size;
  std::vector<ViewObservation> right, left;
  auto corners = [&](const std::string& f, std::vector<cv::Point2f>& pts) {
    const cv::Mat g = cv::imread(f, cv::IMREAD_GRAYSCALE);
    size = g.size();
    if (!cv::findChessboardCorners(g, {9, 6}, pts, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) return false;
    cv::cornerSubPix(g, pts, {11, 11}, {-1, -1}, {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01});
    return true;
  };
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> ir, il;
  for (size_t i = 0; i < rf.size(); ++i) {
    std::vector<cv::Point2f> pr, pl;
    if (!corners(rf[i], pr) || !corners(lf[i], pl)) continue;
    right.push_back({rf[i], spec.object_points(), pr, ""});
    left.push_back({lf[i], spec.object_points(), pl, ""});
    obj.push_back(spec.object_points()), ir.push_back(pr), il.push_back(pl);
  }
  ASSERT_GE(right.size(), 8u);
  CalibrationOptions opt;
  opt.reject_rms_factor = opt.reject_point_factor = 1e9;
  const StereoResult s = calibrate_stereo(right, left, size, opt);
  // OpenCV: each camera's calibrateCamera, then stereoCalibrate refining everything (the same cost as ours).
  cv::Mat K1, D1, K2, D2, R, T, E, F;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(obj, ir, size, K1, D1, rv, tv);
  cv::calibrateCamera(obj, il, size, K2, D2, rv, tv);
  const double rms = cv::stereoCalibrate(obj, ir, il, K1, D1, K2, D2, size, R, T, E, F, cv::CALIB_USE_INTRINSIC_GUESS,
                                         {cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 300, 1e-12});
  const cv::Matx33d Rd(R.ptr<double>());
  const cv::Vec3d Td(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  cv::Vec3d dr;
  cv::Rodrigues(cv::Matx33d(s.R.t() * Rd), dr);
  const double baseline = cv::norm(s.T_mm), baseline_cv = cv::norm(Td);
  std::printf("stereo photographs, %d pairs: baseline ours %.3f mm, stereoCalibrate %.3f mm; rotation difference %.4f deg;"
              " rms ours %.4f px, OpenCV %.4f px\n", s.pairs, baseline, baseline_cv, cv::norm(dr) * 180 / M_PI, s.rms_px, rms);
  EXPECT_NEAR(baseline / baseline_cv, 1.0, 0.01);
  EXPECT_LT(cv::norm(dr) * 180 / M_PI, 0.1);
}

}  // namespace
}  // namespace humanpt::calib
