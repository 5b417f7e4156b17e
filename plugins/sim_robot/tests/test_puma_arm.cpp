// The replay's dry run (core/calibration) through the PUMA's ArmKinematics (PumaArm), as the replay
// uses it with the simulated arm or the ALTER robot.
#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/sim_robot/puma_arm.hpp>

#include <humanpt/test/line_path.hpp>

#include <gtest/gtest.h>

using namespace humanpt;
using namespace humanpt::calibration;

using humanpt::test::line_path;

TEST(PumaArm, ForwardIsTheBaseTimesTheKinematics) {
  Pose wTb = Pose::Identity();
  wTb.translation() = Vec3(0, 0, 300);
  const PumaKinematics kin;
  const PumaArm arm(kin, wTb);
  Joints q;
  q << 0.1, -0.9, -0.4, 0.2, 0.7, -0.3;
  const Pose expected = wTb * kin.forward(q);
  EXPECT_LT((arm.forward(ArmKinematics::JointVector(q)).matrix() - expected.matrix()).norm(), 1e-9);
  const auto back = arm.inverse(expected, ArmKinematics::JointVector(q) * 0.9);
  ASSERT_TRUE(back.has_value());
  EXPECT_LT((arm.forward(*back).matrix() - expected.matrix()).norm(), 1e-6);
  // Margin: joint 2 (-0.9 rad) is 1.02 rad from its -110 deg limit, the closest of the six.
  EXPECT_NEAR(arm.limit_margin_rad(ArmKinematics::JointVector(q)), deg2rad(110) - 0.9, 1e-12);
  EXPECT_FALSE(arm.inverse(expected, ArmKinematics::JointVector(3)).has_value());  // a seed of 3 joints
}

TEST(DryRun, AcceptsAReachablePath) {
  Pose wTb = Pose::Identity();
  wTb.translation() = Vec3(0, 0, 300);
  const PumaArm arm(PumaKinematics(), wTb);
  Pose fTt = Pose::Identity();
  const PathGeometry g(line_path({200, 700, 0}, {300, 700, 0}, 10));
  ArmKinematics::JointVector seed(6);
  seed << deg2rad(90), deg2rad(-30), deg2rad(20), 0, deg2rad(-40), 0;
  std::vector<ArmKinematics::JointVector> q;
  const auto f = dry_run(g, fTt, arm, seed, {}, &q);
  EXPECT_FALSE(f.has_value()) << (f ? describe(*f) : "");
  EXPECT_EQ(q.size(), g.size());
}

TEST(DryRun, RefusesAPointThreeMetresAwayNamingTheSample) {
  Pose wTb = Pose::Identity();
  wTb.translation() = Vec3(0, 0, 300);
  const PumaArm arm(PumaKinematics(), wTb);
  auto samples = line_path({200, 700, 0}, {300, 700, 0}, 10);
  samples[7].X_WP.y_mm = 3000;
  const PathGeometry g(samples);
  ArmKinematics::JointVector seed(6);
  seed << deg2rad(90), deg2rad(-30), deg2rad(20), 0, deg2rad(-40), 0;
  ReachLimits samples_only;
  samples_only.step_mm = 0;
  const auto f = dry_run(g, Pose::Identity(), arm, seed, samples_only);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->index, 7u);
  EXPECT_NE(describe(*f).find("sample 7 (270.00 3000.00 0.00 mm"), std::string::npos) << describe(*f);
  EXPECT_NE(f->reason.find("no inverse kinematics"), std::string::npos);
  // With the interpolated poses checked, the way there fails first, still naming sample 7.
  const auto g7 = dry_run(g, Pose::Identity(), arm, seed, {});
  ASSERT_TRUE(g7.has_value());
  EXPECT_EQ(g7->index, 7u);
  EXPECT_NE(g7->reason.find("between samples 6 and 7"), std::string::npos) << describe(*g7);
}

TEST(DryRun, ChecksBetweenSamples) {
  Pose wTb = Pose::Identity();
  wTb.translation() = Vec3(0, 0, 300);
  const PumaArm arm(PumaKinematics(), wTb);
  // Both ends reachable, the straight line between them passes through the robot's base column.
  std::vector<PathSample> s{{0, {300, 700, 0, 0, 90, 0}}, {1, {-300, -700, 0, 0, 90, 0}}};
  const PathGeometry g(s);
  ArmKinematics::JointVector seed(6);
  seed << deg2rad(90), deg2rad(-30), deg2rad(20), 0, deg2rad(-40), 0;
  const auto f = dry_run(g, Pose::Identity(), arm, seed, {});
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->index, 1u);
  EXPECT_NE(f->reason.find("between samples 0 and 1"), std::string::npos) << describe(*f);
}
