// The intrinsics in the hand-eye calibration (intrinsics.hpp): refined jointly against simulated cells whose
// camera file is deliberately wrong (the truth known), their prior, and the file's covariance propagated into
// fTc's SDs when they are held fixed.
#include "handeye_scenes.hpp"

#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/intrinsics.hpp>
#include <humanpt/handeye/solver.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace humanpt::handeye {
namespace {

using testing::Cell;

// A diagonal prior: SDs of fx fy cx cy (px) and of the five distortion coefficients.
IntrinsicsCovariance diagonal(double sd_px, double sd_dist) {
  IntrinsicsCovariance c;
  for (int k = 0; k < 9; ++k) c.cov(k, k) = std::pow(k < 4 ? sd_px : sd_dist, 2);
  return c;
}

double norm3(const std::array<double, 6>& a, int from) {
  return std::sqrt(a[from] * a[from] + a[from + 1] * a[from + 1] + a[from + 2] * a[from + 2]);
}

SolverOptions quick() {
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  return o;
}

// The camera file of the cell, wrong by a principal point 3 px right and 2.5 px up and a focal length 0.3 %
// long (a calibration from too few views, or another zoom setting).
calib::CameraModel wrong_camera(const Cell& c) {
  calib::CameraModel w = c.camera;
  w.cx += 3.0, w.cy -= 2.5, w.fx *= 1.003, w.fy *= 1.003;
  return w;
}

TEST(HandEyeIntrinsics, TheJointRefinementRecoversAWrongPrincipalPointAndFocalLengthWithinItsSDs) {
  const Cell c = testing::default_cell();
  const calib::CameraModel file = wrong_camera(c);
  SolverOptions o = quick();
  o.intrinsics_covariance = diagonal(3.0, 0);  // a prior the errors are within (the lens held as it is)
  int closer = 0;
  const int cells = 3;
  for (unsigned seed = 1; seed <= unsigned(cells); ++seed) {
    const auto st = testing::pixel_stations(c, 15, 0.05, 40 + seed);
    o.refine_intrinsics = IntrinsicsMode::fixed;
    const HandEyeResult fixed = calibrate_hand_eye(st, &file, o);
    o.refine_intrinsics = IntrinsicsMode::pinhole;
    const HandEyeResult joint = calibrate_hand_eye(st, &file, o);
    const IntrinsicsResult& I = joint.intrinsics;
    ASSERT_EQ(I.mode, IntrinsicsMode::pinhole);
    EXPECT_TRUE(I.prior);
    EXPECT_DOUBLE_EQ(I.file.cx, file.cx);
    const double truth[4] = {c.camera.fx, c.camera.fy, c.camera.cx, c.camera.cy};
    const double got[4] = {I.used.fx, I.used.fy, I.used.cx, I.used.cy};
    const double given[4] = {file.fx, file.fy, file.cx, file.cy};
    for (int k = 0; k < 4; ++k) {
      ASSERT_GT(I.sd[std::size_t(k)], 0) << calib::kParameterNames[std::size_t(k)];
      // The stations tell far more than the 3 px prior (54 corners at 0.05 px, 15 stations).
      EXPECT_LT(I.sd[std::size_t(k)], 0.4) << calib::kParameterNames[std::size_t(k)];
      EXPECT_LT(std::abs(got[k] - truth[k]), 3 * I.sd[std::size_t(k)]) << calib::kParameterNames[std::size_t(k)] << " seed " << seed;
      EXPECT_LT(std::abs(got[k] - truth[k]), 0.4 * std::abs(given[k] - truth[k])) << calib::kParameterNames[std::size_t(k)];
    }
    for (int k = 4; k < 9; ++k) EXPECT_EQ(I.used.dist[std::size_t(k - 4)], file.dist[std::size_t(k - 4)]);  // pinhole: lens fixed
    const auto [fmm, fdeg] = pose_difference(fixed.fTc, c.fTc);
    const auto [jmm, jdeg] = pose_difference(joint.fTc, c.fTc);
    if (jmm < fmm && jdeg < fdeg) ++closer;
    EXPECT_LT(jmm, 3 * norm3(joint.sd.sd_local, 0)) << "seed " << seed;
    EXPECT_LT(jdeg, 3 * norm3(joint.sd.sd_local, 3)) << "seed " << seed;
    // Refining adds the intrinsics' share to fTc's SDs.
    EXPECT_GT(norm3(joint.sd.sd_local, 3), norm3(I.fTc_sd_hand_eye_only.sd_local, 3));
    std::printf("  seed %u: fixed %.3f mm %.4f deg, joint %.3f mm %.4f deg; cx %.3f +- %.3f (truth %.3f), fx %.3f +- %.3f (truth %.3f)\n", seed,
                fmm, fdeg, jmm, jdeg, I.used.cx, I.sd[2], c.camera.cx, I.used.fx, I.sd[0], c.camera.fx);
  }
  EXPECT_EQ(closer, cells);
}

TEST(HandEyeIntrinsics, AllIntrinsicsWithoutAPriorComeFromTheStationsAlone) {
  const Cell c = testing::psvs_camera_cell();
  calib::CameraModel file = wrong_camera(c);
  file.dist[0] += 0.01;  // k1 wrong too
  SolverOptions o = quick();
  o.refine_intrinsics = IntrinsicsMode::all;  // no covariance: no prior
  const auto st = testing::pixel_stations(c, 15, 0.1, 7, nullptr, 330);
  const HandEyeResult r = calibrate_hand_eye(st, &file, o);
  const IntrinsicsResult& I = r.intrinsics;
  EXPECT_FALSE(I.prior);
  EXPECT_LT(std::abs(I.used.cx - c.camera.cx), 3 * I.sd[2]);
  EXPECT_LT(std::abs(I.used.fx - c.camera.fx), 3 * I.sd[0]);
  EXPECT_LT(std::abs(I.used.dist[0] - c.camera.dist[0]), 3 * I.sd[4]);
  EXPECT_LT(std::abs(I.used.dist[0] - c.camera.dist[0]), 0.2 * 0.01);
  const auto [mm, deg] = pose_difference(r.fTc, c.fTc);
  EXPECT_LT(mm, 3 * norm3(r.sd.sd_local, 0));
  EXPECT_LT(deg, 3 * norm3(r.sd.sd_local, 3));
}

bool warned(const HandEyeResult& r, const std::string& word) {
  for (const auto& w : r.warnings)
    if (w.reason.find(word) != std::string::npos) return true;
  return false;
}

TEST(HandEyeIntrinsics, IntrinsicsThatMoveFarFromTheFilesAreWarnedAbout) {
  const Cell c = testing::default_cell();
  const auto st = testing::pixel_stations(c, 15, 0.05, 41);
  SolverOptions o = quick();
  o.refine_intrinsics = IntrinsicsMode::pinhole;
  o.intrinsics_covariance = diagonal(3.0, 0);  // the 3 px error is within the prior: no warning
  EXPECT_FALSE(warned(calibrate_hand_eye(st, &c.camera, o), "moved far")) << "the true camera";
  const calib::CameraModel file = wrong_camera(c);
  EXPECT_FALSE(warned(calibrate_hand_eye(st, &file, o), "moved far"));
  o.intrinsics_covariance = diagonal(0.5, 0);  // a file that claims 0.5 px: the 3 px change is about 6 SD
  const HandEyeResult r = calibrate_hand_eye(st, &file, o);
  EXPECT_TRUE(warned(r, "moved far from the camera file's: fx")) << (r.warnings.empty() ? "no warning" : r.warnings.front().reason);
  EXPECT_TRUE(warned(r, " cx -"));
}

TEST(HandEyeIntrinsics, TheJointRefinementWorksWithTheArmModelledToo) {
  // The arm's pose error modelled (errors in variables) and the intrinsics refined: both whiten the corners by
  // their own noise; the flange poses here are exact, so the corrections stay small and cx is found as before.
  const Cell c = testing::default_cell();
  const calib::CameraModel file = wrong_camera(c);
  SolverOptions o = quick();
  o.refine_intrinsics = IntrinsicsMode::all;
  o.intrinsics_covariance = diagonal(3.0, 0.05);
  o.robot_sd_mm = 0.5, o.robot_sd_deg = 0.05;
  const auto st = testing::pixel_stations(c, 15, 0.05, 43);
  const HandEyeResult r = calibrate_hand_eye(st, &file, o);
  ASSERT_TRUE(r.arm_model);
  EXPECT_LT(std::abs(r.intrinsics.used.cx - c.camera.cx), 3 * r.intrinsics.sd[2] + 0.01);
  EXPECT_LT(std::abs(r.intrinsics.used.cx - c.camera.cx), 0.4 * 3.0);
  EXPECT_LT(std::abs(r.intrinsics.used.fx - c.camera.fx), 3 * r.intrinsics.sd[0] + 0.01);
  const auto [mm, deg] = pose_difference(r.fTc, c.fTc);
  EXPECT_LT(mm, 3 * norm3(r.sd.sd_local, 0));
  EXPECT_LT(deg, 3 * norm3(r.sd.sd_local, 3));
  for (const auto& s : r.stations) EXPECT_LT(s.arm_correction_mm, 0.5) << s.name;
}

TEST(HandEyeIntrinsics, PinholeHoldsTheLensAndPropagatesItsUncertainty) {
  // The file's k1 off by 0.008 (its SD), fx..cy right: pinhole mode cannot correct the lens, but its SDs
  // must cover what the wrong lens does to fTc; without the lens's covariance they do not.
  const Cell c = testing::default_cell();
  calib::CameraModel file = c.camera;
  file.dist[0] += 0.008;
  SolverOptions o = quick();
  o.refine_intrinsics = IntrinsicsMode::pinhole;
  o.intrinsics_covariance = diagonal(3.0, 0);
  o.intrinsics_covariance.cov(4, 4) = 0.008 * 0.008;
  const auto st = testing::pixel_stations(c, 15, 0.05, 45);
  const HandEyeResult r = calibrate_hand_eye(st, &file, o);
  EXPECT_TRUE(r.intrinsics.propagated);
  EXPECT_EQ(r.intrinsics.used.dist[0], file.dist[0]);
  const auto [mm, deg] = pose_difference(r.fTc, c.fTc);
  o.intrinsics_covariance.cov(4, 4) = 0;
  const HandEyeResult n = calibrate_hand_eye(st, &file, o);
  EXPECT_FALSE(n.intrinsics.propagated);
  std::printf("  k1 off by its SD: fTc %.4f mm %.5f deg; SDs with the lens's share %.4f mm %.5f deg, without %.4f mm %.5f deg\n", mm, deg,
              norm3(r.sd.sd_local, 0), norm3(r.sd.sd_local, 3), norm3(n.sd.sd_local, 0), norm3(n.sd.sd_local, 3));
  EXPECT_LT(mm, 3 * norm3(r.sd.sd_local, 0));
  EXPECT_LT(deg, 3 * norm3(r.sd.sd_local, 3));
  EXPECT_GT(norm3(r.sd.sd_local, 0), 1.5 * norm3(n.sd.sd_local, 0));
  EXPECT_GT(mm, 3 * norm3(n.sd.sd_local, 0));
}

TEST(HandEyeIntrinsics, ATightPriorHoldsTheIntrinsicsAtTheFilesValues) {
  const Cell c = testing::default_cell();
  const calib::CameraModel file = wrong_camera(c);
  SolverOptions o = quick();
  o.refine_intrinsics = IntrinsicsMode::pinhole;
  o.intrinsics_covariance = diagonal(0.001, 0);
  const auto st = testing::pixel_stations(c, 15, 0.1, 11);
  const HandEyeResult r = calibrate_hand_eye(st, &file, o);
  // The prior wins by its weight: the stations' information is some 1e4 times weaker than 0.001 px's.
  EXPECT_NEAR(r.intrinsics.used.cx, file.cx, 0.01);
  EXPECT_NEAR(r.intrinsics.used.fx, file.fx, 0.01);
  EXPECT_LE(r.intrinsics.sd[2], 0.0011);
}

TEST(HandEyeIntrinsics, HeldFixedTheFilesCovarianceIsPropagatedIntoTheSDs) {
  // Only cx uncertain (1 px): a principal point shift turns the camera's rays by cx / fx about its y axis, and
  // fTc's rotation follows it, so the SDs gain about 1 / fx rad of rotation.
  const Cell c = testing::psvs_camera_cell();
  SolverOptions o = quick();
  IntrinsicsCovariance cov;
  cov.cov(2, 2) = 1.0;
  o.intrinsics_covariance = cov;
  const auto st = testing::pixel_stations(c, 15, 0.1, 5, nullptr, 330);
  const HandEyeResult r = calibrate_hand_eye(st, &c.camera, o);
  ASSERT_TRUE(r.intrinsics.propagated);
  const double total = norm3(r.sd.sd_local, 3), alone = norm3(r.intrinsics.fTc_sd_hand_eye_only.sd_local, 3);
  const double added_deg = std::sqrt(total * total - alone * alone);
  EXPECT_NEAR(added_deg, rad2deg(1.0 / c.camera.fx), 0.15 * rad2deg(1.0 / c.camera.fx));
  // Without a covariance nothing is added, and the result is the same fit.
  const HandEyeResult plain = calibrate_hand_eye(st, &c.camera, quick());
  EXPECT_FALSE(plain.intrinsics.propagated);
  EXPECT_NEAR(norm3(plain.sd.sd_local, 3), alone, 1e-9);
  const auto [mm, deg] = pose_difference(plain.fTc, r.fTc);
  EXPECT_LT(mm, 1e-9);
  EXPECT_LT(deg, 1e-9);

  // With the camera file wrong by 1 px in cx, the propagated SDs cover the error; the hand-eye's alone do not.
  calib::CameraModel file = c.camera;
  file.cx += 1.0;
  const HandEyeResult w = calibrate_hand_eye(st, &file, o);
  const auto [wmm, wdeg] = pose_difference(w.fTc, c.fTc);
  EXPECT_LT(wdeg, 3 * norm3(w.sd.sd_local, 3));
  EXPECT_GT(wdeg, 3 * norm3(w.intrinsics.fTc_sd_hand_eye_only.sd_local, 3));
}

TEST(HandEyeIntrinsics, ThreeDStationsRefuseTheRefinementAndTheModesParse) {
  std::vector<Station> st(3);
  for (auto& s : st) s.target_mm = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0)}, s.camera_mm = s.target_mm, s.name = "s";
  SolverOptions o;
  o.refine_intrinsics = IntrinsicsMode::pinhole;
  EXPECT_THROW(calibrate_hand_eye(st, nullptr, o), std::invalid_argument);
  EXPECT_EQ(parse_intrinsics_mode("off"), IntrinsicsMode::fixed);
  EXPECT_EQ(parse_intrinsics_mode("all"), IntrinsicsMode::all);
  EXPECT_STREQ(to_string(parse_intrinsics_mode("pinhole")), "pinhole");
  EXPECT_THROW(parse_intrinsics_mode("yes"), std::invalid_argument);
}

// The change test of --refine-intrinsics auto against hand-computed values: a diagonal covariance gives the
// sum of the squared changes in SDs; two correlated parameters (rho) the 2 x 2 form
// (z1^2 - 2 rho z1 z2 + z2^2) / (1 - rho^2); a covariance with a zero variance cannot be inverted.
TEST(HandEyeIntrinsics, TheChangeTestIsTheMahalanobisDistanceInTheFilesCovariance) {
  calib::CameraModel file;
  file.fx = 800, file.fy = 801, file.cx = 400, file.cy = 300, file.dist = {-0.2, 0.05, 0.001, -0.001, 0.01};
  IntrinsicsCovariance c;
  c.full = true;
  const double sd[9] = {0.5, 0.5, 0.3, 0.3, 1e-3, 2e-3, 1e-4, 1e-4, 4e-3};
  for (int k = 0; k < 9; ++k) c.cov(k, k) = sd[k] * sd[k];
  calib::CameraModel moved = file;
  moved.fx += 1.0, moved.cy -= 0.6, moved.dist[1] += 4e-3;  // 2, -2 and 2 SDs
  EXPECT_NEAR(intrinsics_change_chi2(file, moved, c), 4 + 4 + 4, 1e-9);
  const double rho = 0.9;
  c.cov(0, 1) = c.cov(1, 0) = rho * sd[0] * sd[1];
  calib::CameraModel both = file;
  both.fx += 0.5, both.fy += 1.0;  // z = 1 and 2
  EXPECT_NEAR(intrinsics_change_chi2(file, both, c), (1 - 2 * rho * 1 * 2 + 4) / (1 - rho * rho), 1e-9);
  EXPECT_NEAR(intrinsics_change_chi2(file, file, c), 0.0, 1e-12);
  EXPECT_EQ(auto_intrinsics_mode(c), IntrinsicsMode::all);  // full, every variance positive
  c.full = false;
  EXPECT_EQ(auto_intrinsics_mode(c), IntrinsicsMode::fixed);  // SDs alone
  c.full = true;
  c.cov(8, 8) = 0;
  EXPECT_EQ(auto_intrinsics_mode(c), IntrinsicsMode::fixed);  // a variance unknown
  EXPECT_TRUE(std::isinf(intrinsics_change_chi2(file, moved, c)));
}

}  // namespace
}  // namespace humanpt::handeye
