// The solver against simulated truth (handeye_scenes.hpp): exact data, noise against the stated SDs, 3D
// observations, the refusals and the warnings.
#include "handeye_scenes.hpp"

#include <humanpt/config.hpp>
#include <humanpt/handeye/closed_form.hpp>
#include <humanpt/handeye/report.hpp>
#include <humanpt/handeye/solver.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/session/params.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace humanpt::handeye {
namespace {

using testing::Cell;
using testing::default_cell;
using testing::pixel_stations;

bool has_warning(const HandEyeResult& r, const std::string& word) {
  for (const auto& w : r.warnings)
    if (w.reason.find(word) != std::string::npos) return true;
  return false;
}

TEST(HandEyeSolver, ExactDataGivesTheTruthAndEveryClosedFormAgrees) {
  const Cell c = default_cell();
  const auto st = pixel_stations(c, 12, 0.0, 3);
  ASSERT_EQ(st.size(), 12u);
  SolverOptions o;
  o.shuffles = 2;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  const auto [mm, deg] = pose_difference(r.fTc, c.fTc);
  EXPECT_LT(mm, 1e-5);
  EXPECT_LT(deg, 1e-6);
  EXPECT_LT(r.rms, 1e-5);
  ASSERT_EQ(r.methods.size(), 6u);
  for (const auto& m : r.methods) {
    ASSERT_TRUE(m.solution.ok) << m.solution.method << ": " << m.solution.failure;
    const auto [a, b] = pose_difference(m.solution.fTc, c.fTc);
    EXPECT_LT(a, 0.01) << m.solution.method;
    EXPECT_LT(b, 1e-3) << m.solution.method;
  }
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front().reason;
  EXPECT_NEAR(r.fitted_scale, 1.0, 1e-7);
}

TEST(HandEyeSolver, NoisyErrorsAgreeWithTheStatedStandardDeviations) {
  const Cell c = default_cell();
  // Over several seeds the error of each component divided by its SD should look like N(0, 1).
  double chi2 = 0;
  int n = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    const auto st = pixel_stations(c, 15, 0.5, seed);
    SolverOptions o;
    o.shuffles = 0, o.leave_one_out = false;
    const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
    const auto e = to_state(r.fTc).as_array(), t = to_state(c.fTc).as_array();
    for (int k = 0; k < 6; ++k) {
      ASSERT_GT(r.sd.sd_state[k], 0);
      const double z = (e[k] - t[k]) / r.sd.sd_state[k];
      chi2 += z * z, ++n;
      EXPECT_LT(std::abs(z), 4.5) << "seed " << seed << " component " << k;
    }
    EXPECT_NEAR(r.sigma, 0.5, 0.05);
    EXPECT_LT(pose_difference(r.fTc, c.fTc).first, 0.5);
  }
  // Mean z^2 near 1: the SDs are neither optimistic nor pessimistic by more than a factor ~1.6.
  EXPECT_GT(chi2 / n, 0.4);
  EXPECT_LT(chi2 / n, 2.5);
}

TEST(HandEyeSolver, CameraFramePosesOfATargetAreObservationsToo) {
  const Cell c = default_cell();
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 0.2);
  const std::vector<Vec3> tob{{0, 0, 0}, {60, 0, 0}, {0, 45, 10}};  // three sources, as the TOB's
  std::vector<Station> st;
  for (int k = 0; k < 12; ++k) {
    const Pose cTo = testing::station_cTo(c, k, 12, rng);
    Station s = station_from_target_pose("tob-" + std::to_string(k), c.bTo * cTo.inverse() * c.fTc.inverse(), cTo, tob);
    for (auto& p : s.camera_mm) p += Vec3(N(rng), N(rng), N(rng));
    st.push_back(s);
  }
  SolverOptions o;
  o.sigma_3d_mm = 0.2;
  const HandEyeResult r = calibrate_hand_eye(st, nullptr, o);
  EXPECT_FALSE(r.pixels);
  const auto [mm, deg] = pose_difference(r.fTc, c.fTc);
  EXPECT_LT(mm, 4 * std::hypot(std::hypot(r.sd.sd_local[0], r.sd.sd_local[1]), r.sd.sd_local[2]) + 0.05);
  EXPECT_LT(deg, 0.2);
  EXPECT_NEAR(r.sigma, 0.2, 0.05);
}

// 3D points measured as a stereo rig measures them: each point's error 6 times larger along the line of sight
// than across it. Weighted by each point's shape (Station::camera_sqrt_info) the fit is the maximum-likelihood
// one: over 8 cells its ^F T_C errors are smaller than the isotropic fit's on the same data (translation and
// rotation, in the mean), and its SDs hold (RMS of error / SD near 1), where the isotropic SDs do not.
TEST(HandEyeSolver, PointsWeightedByTheirShapeBeatTheIsotropicFitAndTheirSDsHold) {
  const Cell c = default_cell();
  const std::vector<Vec3> tob{{0, 0, 0}, {60, 0, 0}, {0, 45, 10}};
  const double lateral_mm = 0.05, depth_mm = 0.3;
  double mm_iso = 0, mm_shaped = 0, deg_iso = 0, deg_shaped = 0, z2 = 0;
  int n_z = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0, 1);
    std::vector<Station> st;
    for (int k = 0; k < 12; ++k) {
      const Pose cTo = testing::station_cTo(c, k, 12, rng);
      Station s = station_from_target_pose("tob-" + std::to_string(k), c.bTo * cTo.inverse() * c.fTc.inverse(), cTo, tob);
      for (auto& p : s.camera_mm) {
        // Along the ray from the camera centre, and two directions across it.
        const Vec3 ray = p.normalized(), a = ray.cross(Vec3::UnitX()).normalized(), b = ray.cross(a);
        const Mat3 cov = depth_mm * depth_mm * ray * ray.transpose() + lateral_mm * lateral_mm * (a * a.transpose() + b * b.transpose());
        s.camera_sqrt_info.push_back(shape_sqrt_information(cov));
        p += depth_mm * N(rng) * ray + lateral_mm * (N(rng) * a + N(rng) * b);
      }
      st.push_back(s);
    }
    SolverOptions o;
    o.sigma_3d_mm = std::cbrt(depth_mm * lateral_mm * lateral_mm);  // the shapes' geometric mean SD
    o.shuffles = 0, o.leave_one_out = false;
    const HandEyeResult shaped = calibrate_hand_eye(st, nullptr, o);
    for (auto& s : st) s.camera_sqrt_info.clear();
    const HandEyeResult iso = calibrate_hand_eye(st, nullptr, o);
    const auto [ms, ds] = pose_difference(shaped.fTc, c.fTc);
    const auto [mi, di] = pose_difference(iso.fTc, c.fTc);
    mm_shaped += ms, deg_shaped += ds, mm_iso += mi, deg_iso += di;
    // The translation's error against its SDs (F's axes).
    const Vec3 e = c.fTc.linear().transpose() * (shaped.fTc.translation() - c.fTc.translation());
    for (int k = 0; k < 3; ++k) z2 += std::pow(e(k) / shaped.sd.sd_local[std::size_t(k)], 2), ++n_z;
    EXPECT_NEAR(shaped.sigma, o.sigma_3d_mm, 0.3 * o.sigma_3d_mm) << seed;  // the shape-weighted residual SD
  }
  std::printf("  mean fTc error over 8 cells: shaped %.4f mm %.5f deg, isotropic %.4f mm %.5f deg; RMS(error / SD) %.2f\n",
              mm_shaped / 8, deg_shaped / 8, mm_iso / 8, deg_iso / 8, std::sqrt(z2 / n_z));
  EXPECT_LT(mm_shaped, mm_iso);
  EXPECT_LT(deg_shaped, deg_iso);
  EXPECT_GT(std::sqrt(z2 / n_z), 0.6);
  EXPECT_LT(std::sqrt(z2 / n_z), 1.6);
  // A covariance that is not one is refused.
  EXPECT_THROW(shape_sqrt_information(Mat3::Zero()), std::invalid_argument);
  Mat3 asym = Mat3::Identity();
  asym(0, 1) = 0.5;
  EXPECT_THROW(shape_sqrt_information(asym), std::invalid_argument);
  // W'W is the inverse of the covariance's shape.
  Mat3 cov;
  cov << 4, 1, 0, 1, 2, 0.5, 0, 0.5, 1;
  const Mat3 W = shape_sqrt_information(cov);
  EXPECT_LT(((W.transpose() * W).inverse() - cov / std::cbrt(cov.determinant())).norm(), 1e-12);
}

// A camera model whose lens folds back near the image's corners (k3 = -1: beyond about 440 px from the
// centre no ray reaches), as a calibration from views that stayed in the middle can give. Two points of one
// station detected in such a corner are left out with a warning naming the station; the result is the one
// with those points taken out by hand.
TEST(HandEyeSolver, PointsWhereTheCameraModelFoldsBackAreLeftOut) {
  Cell c = default_cell();
  c.camera.dist[4] = -1.0;
  auto st = pixel_stations(c, 10, 0.1, 12);
  ASSERT_EQ(st.size(), 10u);
  for (const Station& s : st)
    for (const Vec2& p : s.image_px) ASSERT_TRUE(c.camera.unproject_valid({p.x(), p.y()})) << s.name;
  ASSERT_FALSE(c.camera.unproject_valid({2, 3}));
  ASSERT_FALSE(c.camera.unproject_valid({797, 596}));
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  auto by_hand = st;
  by_hand[4].image_px.erase(by_hand[4].image_px.begin() + 7), by_hand[4].target_mm.erase(by_hand[4].target_mm.begin() + 7);
  by_hand[4].image_px.erase(by_hand[4].image_px.begin() + 2), by_hand[4].target_mm.erase(by_hand[4].target_mm.begin() + 2);
  st[4].image_px[2] = Vec2(2, 3), st[4].image_px[7] = Vec2(797, 596);  // misfound, in the folded corners
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o), want = calibrate_hand_eye(by_hand, &c.camera, o);
  EXPECT_TRUE(has_warning(r, st[4].name + ": 2 of 54 points lie where the camera model folds back"));
  const auto [mm, deg] = pose_difference(r.fTc, want.fTc);
  EXPECT_LT(mm, 1e-9);
  EXPECT_LT(deg, 1e-9);
  EXPECT_EQ(r.points, want.points);
}

TEST(HandEyeSolver, FewerThanThreeStationsAreRefused) {
  const Cell c = default_cell();
  auto st = pixel_stations(c, 2, 0.5, 1);
  try {
    calibrate_hand_eye(st, &c.camera);
    FAIL() << "no exception";
  } catch (const DegenerateInput& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
}

TEST(HandEyeSolver, ParallelRotationAxesAreRefused) {
  Cell c = default_cell();
  // Every station turns the flange about its own z axis only (joint 6): fTc's z offset is unobservable.
  const auto obj = c.board.object_points();
  std::vector<Station> st;
  std::mt19937 rng(1);
  const Pose bTf0 = c.bTo * testing::station_cTo(c, 0, 1, rng).inverse() * c.fTc.inverse();
  for (int k = 0; k < 8; ++k) {
    Station s;
    s.name = "spin-" + std::to_string(k);
    s.bTf = bTf0;
    s.bTf.linear() = bTf0.linear() * rotation_from_vector(Vec3(0, 0, deg2rad(6.0 * k - 20)));
    s.bTf.translation() += Vec3(10 * k, -5 * k, 3 * k);
    const Pose cTo = (s.bTf * c.fTc).inverse() * c.bTo;
    for (const auto& p : obj) {
      const Vec3 q = cTo * Vec3(p.x, p.y, p.z);
      const cv::Point2d px = c.camera.project_normalised(q.x() / q.z(), q.y() / q.z());
      s.target_mm.emplace_back(p.x, p.y, p.z), s.image_px.emplace_back(px.x, px.y);
    }
    st.push_back(s);
  }
  try {
    calibrate_hand_eye(st, &c.camera);
    FAIL() << "no exception";
  } catch (const DegenerateInput& e) {
    EXPECT_NE(std::string(e.what()).find("parallel axes"), std::string::npos) << e.what();
  }
}

TEST(HandEyeSolver, AMisstatedBoardSizeIsWarnedWithTheSizeThatFits) {
  Cell c = default_cell();
  Cell printed = c;
  printed.board.square_mm = 23.6 * 1.03;  // the print came out 3% larger than stated
  auto st = pixel_stations(printed, 15, 0.3, 7);
  const auto stated = c.board.object_points();
  for (auto& s : st)
    for (std::size_t i = 0; i < stated.size(); ++i) s.target_mm[i] = Vec3(stated[i].x, stated[i].y, stated[i].z);
  SolverOptions o;
  o.stated_size_mm = 23.6, o.shuffles = 0;
  const HandEyeResult fixed = calibrate_hand_eye(st, &c.camera, o);
  EXPECT_NEAR(fixed.fitted_scale, 1.03, 0.002);
  ASSERT_TRUE(has_warning(fixed, "disagrees with the robot's motion")) << "no scale warning";
  EXPECT_TRUE(has_warning(fixed, "24.3")) << "the size that fits (24.308 mm) is not in the warning";
  o.free_scale = true;
  const HandEyeResult free = calibrate_hand_eye(st, &c.camera, o);
  EXPECT_NEAR(free.scale, 1.03, 0.002);
  EXPECT_LT(pose_difference(free.fTc, c.fTc).first, 0.5);
  EXPECT_LT(pose_difference(free.fTc, c.fTc).first, pose_difference(fixed.fTc, c.fTc).first);
}

TEST(HandEyeSolver, AStationWithAWrongRobotPoseIsNamedAsOutlierAndBarelyMovesTheResult) {
  const Cell c = default_cell();
  auto st = pixel_stations(c, 15, 0.3, 11);
  st[6].bTf.translation() += Vec3(12, -8, 5);  // a pose recorded from the wrong moment
  SolverOptions o;
  o.shuffles = 0;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  EXPECT_TRUE(r.stations[6].outlier);
  int outliers = 0;
  for (const auto& s : r.stations) outliers += s.outlier;
  EXPECT_EQ(outliers, 1);
  EXPECT_TRUE(has_warning(r, "station-7: outlier"));
  EXPECT_GT(r.leave_one_out.per_run_mm[6], r.leave_one_out.per_run_mm[5]);
}

// One station's recorded arm pose is off by a known motion d at the flange; every other station is exact. Solved
// without it, every method finds the truth, so the target seen from it through the recorded pose is off by
// exactly what d does to the target: the angle of d, and |d p - p| with p the target's position in F.
TEST(HandEyeSolver, AHeldOutStationIsPredictedFromTheOthersAndItsKnownErrorFound) {
  const Cell c = default_cell();
  std::vector<Pose> cTo;
  auto st = pixel_stations(c, 15, 0.0, 7, &cTo);
  ASSERT_EQ(st.size(), 15u);
  const int bad = 6;
  Pose d = Pose::Identity();
  d.linear() = rotation_from_vector(deg2rad(0.5) * Vec3(0.3, -0.8, 0.5).normalized());
  d.translation() = Vec3(4, -3, 2);
  st[bad].bTf = st[bad].bTf * d;
  const Vec3 p = (c.fTc * cTo[bad]).translation();
  const double want_mm = (d * p - p).norm();
  SolverOptions o;
  o.shuffles = 0;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  ASSERT_TRUE(r.refined_held_out.done) << r.refined_held_out.reason;
  EXPECT_EQ(r.refined_held_out.stations, 15);
  EXPECT_NEAR(r.refined_held_out.per_station_mm[bad], want_mm, 1e-3);
  EXPECT_NEAR(r.refined_held_out.per_station_deg[bad], 0.5, 1e-5);
  EXPECT_NEAR(r.refined_held_out.worst_mm, want_mm, 1e-3);
  // The RMS is over the stations predicted: the bad one dominates, the others (solved with it) are near 0.
  EXPECT_GE(r.refined_held_out.rms_mm, want_mm / std::sqrt(15.0));
  EXPECT_LT(r.refined_held_out.rms_mm, 1.2 * want_mm / std::sqrt(15.0));
  EXPECT_GT(r.refined_held_out.rms_residual, 0.5);  // the bad station's corners are pixels off under the prediction
  for (const auto& m : r.methods) {
    ASSERT_TRUE(m.held_out.done) << m.solution.method << ": " << m.held_out.reason;
    EXPECT_NEAR(m.held_out.per_station_mm[bad], want_mm, 0.02) << m.solution.method;
    EXPECT_NEAR(m.held_out.per_station_deg[bad], 0.5, 2e-3) << m.solution.method;
  }
  std::printf("held-out station %d: %.4f mm %.5f deg (expected %.4f mm, 0.5 deg); RMS over 15: %.4f mm\n", bad + 1,
              r.refined_held_out.per_station_mm[bad], r.refined_held_out.per_station_deg[bad], want_mm, r.refined_held_out.rms_mm);
}

// A camera model whose optical centre is not C's origin (a PSVS virtual camera through one light path): the
// corners are that view's, and fTc comes out for C, not for the view.
TEST(HandEyeSolver, AViewWhoseCentreIsOffsetFromCGivesTheMountOfC) {
  Cell c = default_cell();
  const Pose fTc = c.fTc;
  const Vec3 centre = PsvsModel(PsvsParams{}).right_centre();  // the right virtual camera's centre in C: (b/2, 0, -b/2)
  Pose cTv = Pose::Identity();
  cTv.translation() = centre;
  c.fTc = fTc * cTv;  // the stations are rendered through the view
  const auto st = pixel_stations(c, 12, 0.0, 3);
  SolverOptions o;
  o.shuffles = 0;
  o.view_centre_mm = centre;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  EXPECT_LT(pose_difference(r.fTc, fTc).first, 1e-5);
  EXPECT_LT(pose_difference(r.fTc, fTc).second, 1e-6);
  EXPECT_LT(r.rms, 1e-5);
  for (const auto& m : r.methods) {
    ASSERT_TRUE(m.solution.ok) << m.solution.method;
    EXPECT_LT(pose_difference(m.solution.fTc, fTc).first, 0.01) << m.solution.method;
  }
  // Without the offset the same data give the view's own mount, 50 mm away.
  o.view_centre_mm = Vec3::Zero();
  const HandEyeResult v = calibrate_hand_eye(st, &c.camera, o);
  EXPECT_LT(pose_difference(v.fTc, c.fTc).first, 1e-5);
  // With noise, the SDs hold for C's mount as they do for a plain camera's (one seed: within 4 SD).
  const auto noisy = pixel_stations(c, 15, 0.5, 9);
  o.view_centre_mm = centre;
  const HandEyeResult n = calibrate_hand_eye(noisy, &c.camera, o);
  EXPECT_NEAR(n.corner_sigma_px, 0.5, 0.05);  // each station's PnP residual, in the view's own frame
  EXPECT_LT(r.corner_sigma_px, 0.02);
  const auto e = to_state(n.fTc).as_array(), t = to_state(fTc).as_array();
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(e[k] - t[k]), 4 * n.sd.sd_state[k]) << k;
}

// hand_eye.yaml's machine-readable SDs (what calibrate-cell's cross-check reads) only when they were computed.
TEST(HandEyeReport, TheSdsBesideTheMountAreWrittenOnlyWhenKnown) {
  HandEyeResult r;
  r.fTc = from_state({1, 2, 3, 10, 20, 30});
  EXPECT_EQ(hand_eye_yaml(r).find("cell_sd"), std::string::npos) << hand_eye_yaml(r);  // a failed covariance: zeros
  r.sd.sd_local = {0.1, 0.2, 0.3, 0.01, 0.02, 0.03};
  const Config c = Config::from_string(hand_eye_yaml(r), "hand_eye.yaml");
  const auto sd = c.section("cell_sd").require<std::vector<double>>("fTc_flange");
  ASSERT_EQ(sd.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(sd[std::size_t(k)], r.sd.sd_local[std::size_t(k)]);
  EXPECT_LT(pose_difference(CellParams::from_config(c).fTc, r.fTc).first, 1e-3);  // a run config takes it as it is
}

TEST(HandEyeSolver, NearDuplicateStationsAreWarnedAndLeftOutOfTheClosedForms) {
  const Cell c = default_cell();
  auto st = pixel_stations(c, 10, 0.3, 2);
  Station dup = st[3];
  dup.name = "station-4-again";
  st.push_back(dup);
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera);
  EXPECT_TRUE(has_warning(r, "too similar"));
  EXPECT_TRUE(r.stations[3].used_by_closed_form);
  EXPECT_FALSE(r.stations[10].used_by_closed_form);
}

TEST(HandEyeSolver, TheShuffledOrderGivesTheSameResult) {
  const Cell c = default_cell();
  const auto st = pixel_stations(c, 15, 1.0, 4);
  SolverOptions o;
  o.shuffles = 4;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  ASSERT_TRUE(r.shuffled.done);
  EXPECT_EQ(r.shuffled.per_run_mm.size(), 4u);
  EXPECT_LT(r.shuffled.max_mm, 1e-3);
  EXPECT_LT(r.shuffled.max_deg, 1e-4);
}

// The detector's order as it would report the board turned by `deg` about its centre: position k lists the
// image of the point that the turn takes point k to (worked out here from the points' coordinates).
std::vector<Vec2> turned_order(const Station& s, int deg) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : s.target_mm) c += p;
  c /= double(s.target_mm.size());
  const Mat3 R = Eigen::AngleAxisd(deg * kPi / 180, Vec3::UnitZ()).toRotationMatrix();
  std::vector<Vec2> out;
  for (const Vec3& p : s.target_mm) {
    const Vec3 q = R * (p - c) + c;
    std::size_t j = 0;
    while (j < s.target_mm.size() && (s.target_mm[j] - q).norm() > 1e-3) ++j;
    EXPECT_LT(j, s.target_mm.size()) << "not a symmetry of the board";
    out.push_back(s.image_px[std::min(j, s.target_mm.size() - 1)]);
  }
  return out;
}

// A chessboard found half-turned at some stations (findChessboardCorners cannot tell it from itself turned):
// without the order put back those stations put the board 180 deg from where the arm's motion says. The
// solver finds them from the motions' rotation angles (no fTc needed), names them, and gives the result of
// the untouched set; also when most stations are turned (the board frame is then the turned one).
TEST(HandEyeSolver, StationsWhoseBoardWasFoundTurnedArePutBackAndNamed) {
  const Cell c = default_cell();  // 9 x 6 inner corners: the half turn is its only symmetry
  const auto st = pixel_stations(c, 12, 0.1, 8);
  ASSERT_EQ(st.size(), 12u);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  const HandEyeResult r0 = calibrate_hand_eye(st, &c.camera, o);
  for (const std::vector<int>& which : {std::vector<int>{2, 5, 9}, std::vector<int>{0, 1, 3, 4, 6, 8, 10}}) {
    auto turned = st;
    for (int i : which) turned[std::size_t(i)].image_px = turned_order(st[std::size_t(i)], 180);
    const HandEyeResult r = calibrate_hand_eye(turned, &c.camera, o);
    const auto [mm, deg] = pose_difference(r.fTc, r0.fTc);
    // The same fit (to the solver's convergence: the majority's board frame is the turned one, another start).
    EXPECT_LT(mm, 1e-4) << which.size() << " turned";
    EXPECT_LT(deg, 1e-5) << which.size() << " turned";
    EXPECT_NEAR(r.rms, r0.rms, 1e-6);
    // The minority is named: those turned, or (most turned) the others.
    std::vector<bool> in(12, false);
    for (int i : which) in[std::size_t(i)] = true;
    const bool majority_turned = which.size() > 6;
    for (std::size_t i = 0; i < 12; ++i) {
      const bool named = in[i] != majority_turned;
      EXPECT_EQ(r.stations[i].turned_deg, named ? 180 : 0) << st[i].name;
      EXPECT_EQ(has_warning(r, st[i].name + ": the target's points were found turned by 180 deg"), named) << st[i].name;
    }
  }
  EXPECT_EQ(std::count_if(r0.stations.begin(), r0.stations.end(), [](const StationResult& x) { return x.turned_deg != 0; }), 0);
}

// A square pattern (6 x 6 inner corners) has quarter turns too: stations found turned by 90 and 270 deg.
TEST(HandEyeSolver, ASquarePatternFoundTurnedByAQuarterIsPutBack) {
  Cell c = default_cell();
  c.board.cols = c.board.rows = 6;
  const auto st = pixel_stations(c, 10, 0.1, 9);
  ASSERT_EQ(st.size(), 10u);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  const HandEyeResult r0 = calibrate_hand_eye(st, &c.camera, o);
  auto turned = st;
  turned[3].image_px = turned_order(st[3], 90);
  turned[7].image_px = turned_order(st[7], 270);
  turned[8].image_px = turned_order(st[8], 180);
  const HandEyeResult r = calibrate_hand_eye(turned, &c.camera, o);
  const auto [mm, deg] = pose_difference(r.fTc, r0.fTc);
  EXPECT_LT(mm, 1e-6);
  EXPECT_LT(deg, 1e-6);
  EXPECT_EQ(r.stations[3].turned_deg, 90);
  EXPECT_EQ(r.stations[7].turned_deg, 270);
  EXPECT_EQ(r.stations[8].turned_deg, 180);
  EXPECT_LT(pose_difference(r0.fTc, c.fTc).first, 0.05);
}

TEST(HandEyeSolver, ModellingTheArmsPoseErrorBeatsTakingThePosesAsExact) {
  // Robot poses with 1 mm / 0.05 deg errors and sharp corners (0.2 px): the errors are per station.
  const Cell c = default_cell();
  double err_exact = 0, err_arm = 0, z2 = 0;
  int n = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    auto st = pixel_stations(c, 15, 0.2, 40 + seed);
    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0, 1);
    for (auto& s : st) {
      Pose d = Pose::Identity();
      d.linear() = rotation_from_vector(Vec3(N(rng), N(rng), N(rng)) * deg2rad(0.05));
      d.translation() = Vec3(N(rng), N(rng), N(rng)) * 1.0;
      s.bTf = s.bTf * d;
    }
    SolverOptions o;
    o.shuffles = 0, o.leave_one_out = false;
    const HandEyeResult exact = calibrate_hand_eye(st, &c.camera, o);
    o.robot_sd_mm = 1.0, o.robot_sd_deg = 0.05;
    const HandEyeResult arm = calibrate_hand_eye(st, &c.camera, o);
    EXPECT_TRUE(arm.arm_model);
    EXPECT_NEAR(arm.corner_sigma_px, 0.2, 0.03);
    err_exact += pose_difference(exact.fTc, c.fTc).first, err_arm += pose_difference(arm.fTc, c.fTc).first;
    const auto e = to_state(arm.fTc).as_array(), t = to_state(c.fTc).as_array();
    for (int k = 0; k < 3; ++k) z2 += std::pow((e[k] - t[k]) / arm.sd.sd_state[k], 2), ++n;
  }
  std::printf("mean fTc error over 6 cells: poses taken as exact %.3f mm, arm modelled %.3f mm; arm model mean (error/SD)^2 %.2f\n",
              err_exact / 6, err_arm / 6, z2 / n);
  EXPECT_LT(err_arm, err_exact);
  // With the arm modelled the SDs are those of the actual errors (they are 3-10x optimistic without it).
  EXPECT_GT(z2 / n, 0.3);
  EXPECT_LT(z2 / n, 3.0);
}

// Variance component estimation on cells whose three error sources are known: corners with sigma_px per
// coordinate, arm poses with sd_mm per axis and sd_deg per axis (in F). Started 3-10x off, it must find them.
TEST(HandEyeSolver, VarianceComponentsRecoverTheCornerAndArmSigmas) {
  const Cell c = default_cell();
  const double sigma_px = 0.3, sd_mm = 0.8, sd_deg = 0.04;
  double sum_px = 0, sum_mm = 0, sum_deg = 0, err_fixed = 0, err_vce = 0;
  const int cells = 4;
  for (int seed = 1; seed <= cells; ++seed) {
    auto st = pixel_stations(c, 20, sigma_px, 60 + seed);
    std::mt19937 rng(100 + seed);
    std::normal_distribution<double> N(0, 1);
    for (auto& s : st) {
      Pose d = Pose::Identity();
      d.linear() = rotation_from_vector(Vec3(N(rng), N(rng), N(rng)) * deg2rad(sd_deg));
      d.translation() = Vec3(N(rng), N(rng), N(rng)) * sd_mm;
      s.bTf = s.bTf * d;
    }
    SolverOptions o;
    o.shuffles = 0, o.leave_one_out = false;
    o.robot_sd_mm = 5.0, o.robot_sd_deg = 0.5;  // far off: only the start
    const HandEyeResult fixed = calibrate_hand_eye(st, &c.camera, o);
    o.estimate_variances = true;
    const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
    ASSERT_TRUE(r.variances.done);
    EXPECT_TRUE(r.variances.converged) << r.variances.note;
    std::printf("cell %d: estimated %.4f px, %.3f mm, %.4f deg (%d iterations; redundancy %.1f %.1f %.1f)\n", seed, r.variances.observation_sd,
                r.variances.robot_sd_mm, r.variances.robot_sd_deg, r.variances.iterations, r.variances.redundancy[0], r.variances.redundancy[1],
                r.variances.redundancy[2]);
    // One cell: the pixel SD from ~2000 redundant coordinates (a few %), the arm's from ~50 each (+-20 %, 2 SD).
    EXPECT_NEAR(r.variances.observation_sd, sigma_px, 0.1 * sigma_px);
    EXPECT_NEAR(r.variances.robot_sd_mm, sd_mm, 0.4 * sd_mm);
    EXPECT_NEAR(r.variances.robot_sd_deg, sd_deg, 0.4 * sd_deg);
    // The redundancies add up to the fit's: observations + priors - parameters.
    const double total = r.variances.redundancy[0] + r.variances.redundancy[1] + r.variances.redundancy[2];
    EXPECT_NEAR(total, 2.0 * r.points + 6.0 * st.size() - (12 + 6.0 * st.size()), 0.5);
    sum_px += r.variances.observation_sd, sum_mm += r.variances.robot_sd_mm, sum_deg += r.variances.robot_sd_deg;
    err_fixed += pose_difference(fixed.fTc, c.fTc).first, err_vce += pose_difference(r.fTc, c.fTc).first;
  }
  std::printf("mean over %d cells: %.4f px (true %.2f), %.3f mm (true %.2f), %.4f deg (true %.3f); fTc error %.3f mm (prior 5 mm, 0.5 deg) "
              "against %.3f mm (estimated)\n", cells, sum_px / cells, sigma_px, sum_mm / cells, sd_mm, sum_deg / cells, sd_deg, err_fixed / cells,
              err_vce / cells);
  // The mean of 4: +-20 % is about 2.5 SD of the arm's estimates.
  EXPECT_NEAR(sum_px / cells, sigma_px, 0.03 * sigma_px);
  EXPECT_NEAR(sum_mm / cells, sd_mm, 0.2 * sd_mm);
  EXPECT_NEAR(sum_deg / cells, sd_deg, 0.2 * sd_deg);
}

// Exact robot poses: the arm's SDs are estimated near zero and the result is the one without the arm model.
TEST(HandEyeSolver, VarianceComponentsOfAnExactArmFallToTheFloor) {
  const Cell c = default_cell();
  const auto st = pixel_stations(c, 15, 0.5, 9);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  const HandEyeResult exact = calibrate_hand_eye(st, &c.camera, o);
  o.estimate_variances = true;
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  ASSERT_TRUE(r.variances.done);
  std::printf("exact arm: estimated %.4f px, %.5f mm, %.6f deg in %d iterations (%s)\n", r.variances.observation_sd, r.variances.robot_sd_mm,
              r.variances.robot_sd_deg, r.variances.iterations, r.variances.note.c_str());
  EXPECT_NEAR(r.variances.observation_sd, 0.5, 0.05);
  // The arm's SDs against what this data could show: 0.5 px at 420 mm is ~0.26 mm across and 0.03 deg.
  EXPECT_LT(r.variances.robot_sd_mm, 0.1);
  EXPECT_LT(r.variances.robot_sd_deg, 0.005);
  // At the floor, not "unestimable": an exact arm is no reason for a warning (calibrate-handeye's default).
  EXPECT_TRUE(r.variances.converged);
  EXPECT_TRUE(r.variances.note.empty()) << r.variances.note;
  EXPECT_FALSE(has_warning(r, "variance estimation"));
  const auto [mm, deg] = pose_difference(r.fTc, exact.fTc);
  EXPECT_LT(mm, 0.1);
  EXPECT_LT(deg, 0.01);
}

TEST(ClosedForm, StationsTooCloseInRotationAreLeftOut) {
  std::vector<Pose> bTf(4, Pose::Identity());
  bTf[1].linear() = rotation_from_vector(Vec3(0, 0, deg2rad(1)));
  bTf[2].linear() = rotation_from_vector(Vec3(0, deg2rad(10), 0));
  bTf[3].linear() = rotation_from_vector(Vec3(0, deg2rad(11), 0));
  EXPECT_EQ(stations_with_rotation(bTf, 3.0), (std::vector<int>{0, 2}));
}

}  // namespace
}  // namespace humanpt::handeye
