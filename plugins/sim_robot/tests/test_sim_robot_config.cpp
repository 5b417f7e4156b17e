// The strict `robot:` config section of SimRobot.
#include <humanpt/sim_robot/sim_robot.hpp>

#include <humanpt/config.hpp>
#include <humanpt/plugin_api.hpp>

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

namespace humanpt {
namespace {

SimRobotParams parse(const std::string& yaml) { return SimRobotParams::from_config(Config::from_string(yaml)); }

TEST(SimRobotConfig, AbsentSectionGivesTheDefaults) {
  const SimRobotParams p = parse("other: {}");
  EXPECT_DOUBLE_EQ(p.period_s, 0.028);
  EXPECT_DOUBLE_EQ(p.physics_step_s, 0.001);
  EXPECT_DOUBLE_EQ(p.max_linear_mm_s, 100);
  EXPECT_NEAR(rad2deg(p.max_angular_rad_s), 60, 1e-12);
  EXPECT_NEAR(rad2deg(p.q0_rad[1]), -60, 1e-12);
  EXPECT_NEAR(rad2deg(p.limits.upper_rad[3]), 266, 1e-12);
  EXPECT_TRUE(p.gravity);
  EXPECT_TRUE(p.wTb.isApprox(Pose::Identity()));
}

TEST(SimRobotConfig, ReadsEveryKey) {
  const SimRobotParams p = parse(R"(
robot:
  period_s: 0.02
  physics_step_s: 0.0005
  q0_deg: [10, -50, -40, 5, 30, -5]
  base: [100, 0, 0, 90, 0, 0]
  max_linear_mm_s: 50
  max_angular_deg_s: 30
  max_joint_deg_s: [60, 60, 60, 90, 90, 90]
  max_joint_accel_deg_s2: [100, 100, 200, 1000, 1000, 1000]
  joint_limits_deg: [[-150, 150], [-100, 100], [-130, 130], [-200, 200], [-90, 90], [-250, 250]]
  joint_limit_margin_deg: 3
  dls_lambda_max: 0.1
  manipulability_threshold: 0.02
  torque_limits_nm: [600, 600, 400, 80, 80, 50]
  gravity: false
)");
  EXPECT_DOUBLE_EQ(p.period_s, 0.02);
  EXPECT_DOUBLE_EQ(p.physics_step_s, 0.0005);
  EXPECT_NEAR(rad2deg(p.q0_rad[0]), 10, 1e-12);
  EXPECT_NEAR(p.wTb.translation().x(), 100, 1e-12);
  EXPECT_NEAR(p.wTb.linear()(1, 0), 1, 1e-12);  // yaw 90: x_B along y_W
  EXPECT_DOUBLE_EQ(p.max_linear_mm_s, 50);
  EXPECT_NEAR(rad2deg(p.max_joint_rad_s[5]), 90, 1e-12);
  EXPECT_NEAR(rad2deg(p.max_joint_accel_rad_s2[2]), 200, 1e-9);
  EXPECT_NEAR(rad2deg(p.limits.lower_rad[5]), -250, 1e-12);
  EXPECT_NEAR(rad2deg(p.joint_limit_margin_rad), 3, 1e-12);
  EXPECT_DOUBLE_EQ(p.dls_lambda_max, 0.1);
  EXPECT_DOUBLE_EQ(p.manipulability_threshold, 0.02);
  EXPECT_DOUBLE_EQ(p.torque_limits_nm[2], 400);
  EXPECT_FALSE(p.gravity);
}

struct BadConfig {
  std::string yaml;
  std::vector<std::string> message_parts;  // each must appear in the ConfigError message
};
void PrintTo(const BadConfig& c, std::ostream* os) { *os << c.yaml; }

class SimRobotBadConfig : public ::testing::TestWithParam<BadConfig> {};

TEST_P(SimRobotBadConfig, IsAConfigErrorNamingTheKeyAndTheExpectation) {
  try {
    parse(GetParam().yaml);
    FAIL() << "no ConfigError for " << GetParam().yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    for (const auto& part : GetParam().message_parts) EXPECT_NE(what.find(part), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Keys, SimRobotBadConfig,
    ::testing::Values(
        BadConfig{"robot: {physics_step_s: 0.003}", {"robot.physics_step_s", "divides robot.period_s"}},
        BadConfig{"robot: {period_s: 0.0285}", {"robot.period_s", "multiple", "physics_step_s"}},
        BadConfig{"robot: {period_s: -1}", {"robot.period_s", "(0, 1]", "-1"}},
        BadConfig{"robot: {physics_step_s: 0.05}", {"robot.physics_step_s", "(0, 0.028]"}},
        BadConfig{"robot: {perod_s: 0.028}", {"robot.perod_s", "unknown key", "period_s"}},
        BadConfig{"robot: {q0_deg: [0, -60, 150, 0, -45, 0]}", {"robot.q0_deg[2]", "joint 3", "[-130, 130]"}},
        BadConfig{"robot: {q0_deg: [0, 0, 0]}", {"robot.q0_deg", "6"}},
        BadConfig{"robot: {base: [0, 0, 0]}", {"robot.base", "[x, y, z, yaw, pitch, roll]"}},
        BadConfig{"robot: {max_linear_mm_s: 0}", {"robot.max_linear_mm_s", "(0, 2000]"}},
        BadConfig{"robot: {max_angular_deg_s: 400}", {"robot.max_angular_deg_s", "(0, 360]"}},
        BadConfig{"robot: {max_joint_deg_s: [1, 2, 3, 4, 5]}", {"robot.max_joint_deg_s", "6"}},
        BadConfig{"robot: {max_joint_deg_s: [1, 2, 3, 4, 5, -6]}", {"robot.max_joint_deg_s[5]", "(0, 1000]"}},
        BadConfig{"robot: {max_joint_accel_deg_s2: [1, 2, 3, 4, 5, 0]}",
                  {"robot.max_joint_accel_deg_s2[5]", "(0, 1e+06]"}},
        BadConfig{"robot: {joint_limits_deg: [[-1, 1], [10, -10], [0, 1], [0, 1], [0, 1], [0, 1]]}",
                  {"robot.joint_limits_deg[1]", "lower < upper"}},
        BadConfig{"robot: {joint_limits_deg: [[-1, 1]]}", {"robot.joint_limits_deg", "6"}},
        BadConfig{"robot: {joint_limit_margin_deg: 30}", {"robot.joint_limit_margin_deg", "[0, 20]"}},
        BadConfig{"robot: {dls_lambda_max: 0}", {"robot.dls_lambda_max", "(0, 1]"}},
        BadConfig{"robot: {manipulability_threshold: 0.7}", {"robot.manipulability_threshold", "(0, 0.5]"}},
        BadConfig{"robot: {torque_limits_nm: [1, 1, 1, 1, 1, 0]}", {"robot.torque_limits_nm[5]", "(0, 100000]"}},
        BadConfig{"robot: {gravity: maybe}", {"robot.gravity", "true or false"}},
        BadConfig{"robot: {joint_limits_deg: [[-160, 160], [-10, 10], [-135, 135], [-266, 266], [-100, 100], "
                  "[-300, 300]]}",
                  {"robot", "default q0_deg"}}));

TEST(SimRobotConfig, FactoryWithoutAConfigIsAConfigError) {
  EXPECT_THROW(SimRobot(ComponentContext{}), ConfigError);
}

}  // namespace
}  // namespace humanpt
