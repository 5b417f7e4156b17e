// SimRobot: the ODE arm behind RobotInterface, and the plugin module.
#include "ode_arm.hpp"
#include <humanpt/sim_robot/sim_robot.hpp>

#include <humanpt/config.hpp>
#include <humanpt/plugin_loader.hpp>

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace humanpt {
namespace {

Joints deg(double a, double b, double c, double d, double e, double f) {
  return (Joints() << a, b, c, d, e, f).finished() * (kPi / 180);
}

RobotState read_state(SimRobot& robot) {
  RobotState s;
  EXPECT_EQ(robot.read(s), RobotStatus::Ok);
  return s;
}

// Flange speed over one period from two successive states: mm/s and deg/s.
struct PeriodSpeed {
  double linear_mm_s, angular_deg_s;
};
PeriodSpeed speed_between(const RobotState& a, const RobotState& b, double period_s) {
  return {(b.wTf.translation() - a.wTf.translation()).norm() / period_s,
          rotation_angle_deg(a.wTf.linear(), b.wTf.linear()) / period_s};
}

// The flange twist that turns joint `i` alone at `rate_rad_s` at the current configuration.
FlangeTwist joint_twist(const SimRobot& robot, int i, double rate_rad_s) {
  const Joints q = robot.joints();
  const Mat3 bRf = robot.kinematics().forward(q).linear();
  const Twist bV = robot.kinematics().jacobian(q).col(i) * rate_rad_s;
  FlangeTwist f;
  f.v_mm_s = bRf.transpose() * bV.head<3>();
  f.w_rad_s = bRf.transpose() * bV.tail<3>();
  return f;
}

TEST(OdeArm, BodiesFollowTheKinematicsAsTheArmMoves) {
  // After 0.5 s of motion on every joint, each link body sits on its DH frame of the measured angles.
  // Measured: 0.44 um and 1.5e-6 rad at the wrist (ODE's constraint drift over 500 steps);
  // tolerances 1e-3 mm and 1e-5 rad.
  const PumaKinematics k;
  OdeArmParams p;
  p.q0_rad = deg(0, -60, -30, 0, 45, 0);
  OdeArm arm(k, p);
  arm.set_rates(deg(20, -10, 15, 30, -20, 40));
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(arm.step(0.001));
  const auto frames = k.frames(arm.joints());
  for (int i = 1; i <= 6; ++i) {
    const Pose body = arm.link_pose(i);
    EXPECT_LT((body.translation() - frames[i - 1].translation()).norm(), 1e-3) << "link " << i;
    EXPECT_LT(deg2rad(rotation_angle_deg(body.linear(), frames[i - 1].linear())), 1e-5) << "link " << i;
  }
}

TEST(OdeArm, UnwrapsJointsTurningPastHalfATurn) {
  // Joint 6 from 170 deg at 100 deg/s for 0.5 s reaches 220 deg (ODE's own angle wraps at 180).
  OdeArmParams p;
  p.q0_rad = deg(0, -60, -30, 0, 45, 170);
  OdeArm arm(PumaKinematics(), p);
  arm.set_rates(deg(0, 0, 0, 0, 0, 100));
  for (int i = 0; i < 500; ++i) ASSERT_TRUE(arm.step(0.001));
  EXPECT_NEAR(rad2deg(arm.joints()[5]), 220, 0.01);
}

TEST(SimRobot, ReadReportsForwardKinematicsInTheWorldAndTheTime) {
  const Config c = Config::from_string("robot: {base: [100, 200, 300, 90, 0, 0]}");
  SimRobot robot(c);
  ASSERT_EQ(robot.start(), RobotStatus::Ok);
  ASSERT_EQ(robot.command(FlangeTwist{}), RobotStatus::Ok);
  const RobotState s = read_state(robot);
  const Pose expected = robot.params().wTb * robot.kinematics().forward(robot.joints());
  EXPECT_LT((s.wTf.translation() - expected.translation()).norm(), 1e-9);
  EXPECT_LT((s.wTf.translation() - Vec3(100, 200, 300)).norm(), 2000);  // sanity: near the base
  EXPECT_NEAR(s.stamp_s, 0.028, 1e-12);
  ASSERT_EQ(s.q_rad.size(), 6u);
  EXPECT_NEAR(s.q_rad[4], deg2rad(45), 1e-6);
  EXPECT_EQ(s.flags, 0u);
}

TEST(SimRobot, StartResetsTheTime) {
  SimRobot robot(SimRobotParams{});
  robot.start();
  for (int i = 0; i < 3; ++i) robot.command(FlangeTwist{});
  EXPECT_NEAR(read_state(robot).stamp_s, 3 * 0.028, 1e-12);
  robot.start();
  EXPECT_EQ(read_state(robot).stamp_s, 0);
}

TEST(SimRobot, OnePeriodMovesTheFlangeByTwistTimesPeriod) {
  // 20 mm/s along x_F for one period: 0.56 mm expected. Measured 0.5597 mm: the first steps lag while
  // the torque-limited motors accelerate the arm. Tolerance 1% (5.6 um).
  SimRobot robot(SimRobotParams{});
  robot.start();
  const RobotState a = read_state(robot);
  FlangeTwist f;
  f.v_mm_s = Vec3(20, 0, 0);
  ASSERT_EQ(robot.command(f), RobotStatus::Ok);
  const Vec3 d_f = a.wTf.linear().transpose() * (read_state(robot).wTf.translation() - a.wTf.translation());
  EXPECT_NEAR(d_f.x(), 0.56, 0.0056);
  EXPECT_LT(d_f.tail<2>().norm(), 0.005);
}

TEST(SimRobot, TwentyPeriodsOfConstantTwistTrack) {
  // 20 periods of 20 mm/s along x_F: 11.2 mm along the initial x_F. Measured 11.192 mm (0.07% lag)
  // and 0.004 mm sideways; tolerances 1% along, 0.05 mm across, orientation unchanged to 1e-3 deg.
  SimRobot robot(SimRobotParams{});
  robot.start();
  const RobotState a = read_state(robot);
  FlangeTwist f;
  f.v_mm_s = Vec3(20, 0, 0);
  for (int i = 0; i < 20; ++i) ASSERT_EQ(robot.command(f), RobotStatus::Ok);
  const RobotState b = read_state(robot);
  const Vec3 d_f = a.wTf.linear().transpose() * (b.wTf.translation() - a.wTf.translation());
  EXPECT_NEAR(d_f.x(), 20 * 0.56, 0.112);
  EXPECT_LT(d_f.tail<2>().norm(), 0.05);
  EXPECT_LT(rotation_angle_deg(a.wTf.linear(), b.wTf.linear()), 1e-3);
}

enum class Commands {
  Huge,           ///< random directions at 1e6 mm/s and 1e4 rad/s
  HugeReversing,  ///< as Huge, every other twist the negation of the one before
  MixedWithPush,  ///< magnitudes log-uniform in 1e-6..1e6, and 1e6 mm/s along x_F in periods 51-99
};

FlangeTwist next_twist(Commands kind, int period, const FlangeTwist& last, std::mt19937& rng) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> exponent(-6, 6);
  if (kind == Commands::HugeReversing && period % 2) return FlangeTwist{-last.v_mm_s, -last.w_rad_s};
  const bool mixed = kind == Commands::MixedWithPush;
  FlangeTwist f;
  f.v_mm_s = Vec3(n(rng), n(rng), n(rng)).normalized() * (mixed ? std::pow(10, exponent(rng)) : 1e6);
  f.w_rad_s = Vec3(n(rng), n(rng), n(rng)).normalized() * (mixed ? std::pow(10, exponent(rng)) : 1e4);
  if (mixed && period % 100 > 50) f.v_mm_s = Vec3(1e6, 0, 0);
  return f;
}

// 200 periods of `kind` from q, one in ten twists made NaN or inf. Every period's flange motion,
// measured from successive wTf, must stay within 1.02 x (100 mm/s, 60 deg/s) and the joints inside
// their limits. Prints the worst period.
void expect_speed_limits_hold(const Joints& q, Commands kind, unsigned seed) {
  SimRobot robot(SimRobotParams{});
  robot.set_joints(q);
  robot.start();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick(0, 9);
  RobotState previous = read_state(robot);
  PeriodSpeed worst{0, 0};
  FlangeTwist f;
  for (int period = 0; period < 200; ++period) {
    f = next_twist(kind, period, f, rng);
    FlangeTwist sent = f;
    const int spoil = pick(rng);
    if (spoil == 0) sent.v_mm_s.y() = std::numeric_limits<double>::quiet_NaN();
    if (spoil == 1) sent.w_rad_s.z() = std::numeric_limits<double>::infinity();
    EXPECT_EQ(robot.command(sent), spoil <= 1 ? RobotStatus::Warning : RobotStatus::Ok) << "period " << period;
    const RobotState now = read_state(robot);
    const PeriodSpeed s = speed_between(previous, now, robot.period_s());
    EXPECT_LE(s.linear_mm_s, 100 * 1.02) << "period " << period;
    EXPECT_LE(s.angular_deg_s, 60 * 1.02) << "period " << period;
    EXPECT_TRUE(robot.kinematics().within_limits(robot.joints())) << "period " << period;
    if (kind == Commands::Huge && spoil > 1) {
      EXPECT_TRUE(now.flags & kSpeedClamped) << "period " << period;
    }
    worst.linear_mm_s = std::max(worst.linear_mm_s, s.linear_mm_s);
    worst.angular_deg_s = std::max(worst.angular_deg_s, s.angular_deg_s);
    previous = now;
  }
  std::printf("worst period: %.4f mm/s, %.4f deg/s\n", worst.linear_mm_s, worst.angular_deg_s);
}

TEST(SimRobot, HugeCommandsNeverExceedTheSpeedLimits) {
  // Measured worst period: 99.99 mm/s, 60.00 deg/s.
  expect_speed_limits_hold(SimRobotParams{}.q0_rad, Commands::Huge, 7);
}

TEST(SimRobot, HugeReversingCommandsAtTheWristSingularityNeverExceedTheSpeedLimits) {
  expect_speed_limits_hold(deg(0, -60, -30, 0, 0, 0), Commands::HugeReversing, 9);
}

TEST(SimRobot, MixedCommandsNearTheElbowSingularityNeverExceedTheSpeedLimits) {
  // Stretched out near q3 = -90 deg the DLS runs large, nearly cancelling rates on joints 2 and 3;
  // without the acceleration limit the lag of the torque-limited motors broke that cancellation
  // (3.25 x the limit on this sequence; 0.9998 x with it).
  expect_speed_limits_hold(deg(0, 5, -80, 0, 45, 0), Commands::MixedWithPush, 7);
}

TEST(SimRobot, FirstPeriodFromRestRespectsTheJointAccelerations) {
  // From rest each joint's mean rate over the first period is at most max_joint_accel x period
  // (5% for the tracking loop).
  SimRobot robot(SimRobotParams{});
  robot.start();
  const Joints q0 = robot.joints();
  FlangeTwist f;
  f.v_mm_s = Vec3(1e6, -1e6, 1e6);
  f.w_rad_s = Vec3(-1e4, 1e4, 1e4);
  robot.command(f);
  const Joints mean_rate = (robot.joints() - q0) / robot.period_s();
  const Joints allowed = robot.params().max_joint_accel_rad_s2 * robot.period_s();
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(mean_rate[i]), allowed[i] * 1.05) << "joint " << i + 1;
}

TEST(SimRobot, NonFiniteCommandHoldsAndWarns) {
  SimRobot robot(SimRobotParams{});
  robot.start();
  const RobotState a = read_state(robot);
  FlangeTwist f;
  f.v_mm_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(robot.command(f), RobotStatus::Warning);
  EXPECT_NE(robot.last_error().find("non-finite"), std::string::npos) << robot.last_error();
  EXPECT_LT((read_state(robot).wTf.translation() - a.wTf.translation()).norm(), 1e-3);
}

TEST(SimRobot, SmallCommandIsNotFlaggedAsClamped) {
  SimRobot robot(SimRobotParams{});
  robot.start();
  FlangeTwist f;
  f.v_mm_s = Vec3(10, 0, 0);
  robot.command(f);
  EXPECT_FALSE(read_state(robot).flags & kSpeedClamped);
}

TEST(SimRobot, JointDrivenTowardsItsLimitStopsBeforeIt) {
  // Joint 5 from 80 deg driven up at 1 rad/s (clamped to 60 deg/s): it stops at the 95 deg margin
  // boundary (limit 100, margin 5), within 0.1 deg, and the robot reports kNearJointLimit.
  SimRobot robot(SimRobotParams{});
  robot.set_joints(deg(0, -60, -30, 0, 80, 0));
  robot.start();
  for (int i = 0; i < 40; ++i) robot.command(joint_twist(robot, 4, 1.0));
  const double q5_deg = rad2deg(robot.joints()[4]);
  EXPECT_LE(q5_deg, 95 + 0.1);
  EXPECT_GE(q5_deg, 95 - 0.1);
  EXPECT_TRUE(read_state(robot).flags & kNearJointLimit);
}

TEST(SimRobot, NearSingularityIsFlagged) {
  SimRobot robot(SimRobotParams{});
  robot.set_joints(deg(0, -60, -30, 0, 2, 0));  // 2 deg from the wrist singularity
  robot.start();
  EXPECT_TRUE(read_state(robot).flags & kNearSingularity);
  robot.set_joints(deg(0, -60, -30, 0, 45, 0));
  EXPECT_FALSE(read_state(robot).flags & kNearSingularity);
}

TEST(SimRobot, StopBringsTheArmToRest) {
  // At full speed, then stop(): the next period moves the flange by < 0.1 mm/s x period.
  SimRobot robot(SimRobotParams{});
  robot.start();
  FlangeTwist f;
  f.v_mm_s = Vec3(0, 100, 0);
  f.w_rad_s = Vec3(0.5, 0, 0);
  for (int i = 0; i < 10; ++i) robot.command(f);
  robot.stop();
  EXPECT_EQ(robot.last_error(), "");
  const RobotState a = read_state(robot);
  robot.command(FlangeTwist{});
  EXPECT_LT(speed_between(a, read_state(robot), robot.period_s()).linear_mm_s, 0.1);
  robot.stop();  // safe twice
}

// Zero command for 2 s under gravity: the flange drifts < 0.05 mm.
void expect_holds_under_gravity(const Joints& q) {
  SimRobot robot(SimRobotParams{});
  robot.set_joints(q);
  robot.start();
  const RobotState a = read_state(robot);
  for (int i = 0; i < 72; ++i) robot.command(FlangeTwist{});  // 2.016 s
  const double drift_mm = (read_state(robot).wTf.translation() - a.wTf.translation()).norm();
  EXPECT_LT(drift_mm, 0.05);
  std::printf("drift over 2 s: %.2e mm\n", drift_mm);
}

TEST(SimRobot, GravityWithZeroCommandHoldsPositionAtQ0) { expect_holds_under_gravity(SimRobotParams{}.q0_rad); }

TEST(SimRobot, GravityWithZeroCommandHoldsTheArmStretchedOut) {
  // Upper arm and forearm near horizontal: the largest gravity torque on joints 2 and 3.
  expect_holds_under_gravity(deg(0, 5, -80, 0, 45, 0));
}

TEST(SimRobot, SetJointsTeleportsAtRestAndRejectsBadAngles) {
  SimRobot robot(SimRobotParams{});
  const Joints q = deg(30, -40, -20, 10, 60, -30);
  robot.set_joints(q);
  EXPECT_LT((robot.joints() - q).norm(), 1e-12);
  EXPECT_THROW(robot.set_joints(deg(0, 0, 0, 0, 120, 0)), std::invalid_argument);
  Joints nan = q;
  nan[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(robot.set_joints(nan), std::invalid_argument);
}

TEST(SimRobotPlugin, LoadsAndCreatesThePuma762) {
  const auto plugin = PluginLoader({HUMANPT_PLUGIN_DIR}).load("sim_robot");
  EXPECT_EQ(plugin->name(), "sim_robot");
  ASSERT_EQ(plugin->components().size(), 1u);
  EXPECT_EQ(plugin->components()[0].name, "puma762");
  EXPECT_EQ(plugin->components()[0].role, Role::Robot);
  const Config c = Config::from_string("robot: {period_s: 0.028, physics_step_s: 0.002}");
  const auto robot = plugin->create_robot("puma762", ComponentContext{&c});
  EXPECT_DOUBLE_EQ(robot->period_s(), 0.028);
  ASSERT_EQ(robot->start(), RobotStatus::Ok);
  FlangeTwist f;
  f.v_mm_s = Vec3(0, 0, 10);
  EXPECT_EQ(robot->command(f), RobotStatus::Ok);
  RobotState s;
  EXPECT_EQ(robot->read(s), RobotStatus::Ok);
  EXPECT_NEAR(s.stamp_s, 0.028, 1e-12);
  robot->stop();
}

TEST(SimRobotPlugin, ConfigErrorsCrossThePluginBoundary) {
  const auto plugin = PluginLoader({HUMANPT_PLUGIN_DIR}).load("sim_robot");
  const Config c = Config::from_string("robot: {physics_step_s: 0.003}");
  EXPECT_THROW(plugin->create_robot("puma762", ComponentContext{&c}), ConfigError);
}

}  // namespace
}  // namespace humanpt
