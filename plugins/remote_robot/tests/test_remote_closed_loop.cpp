// The circle experiment through remote_robot <-> RobotServer <-> sim_robot (loopback, server on a
// thread), against the same run with sim_robot loaded directly. The server advances the arm by one
// period per command and the doubles cross the wire bit-exactly, so the runs agree; measured: every
// per-cycle servo error and every table entry identical (difference 0), bound asserted 1e-9.
#include <humanpt/test/session_run.hpp>
#include "test_remote_mock.hpp"

#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/config.hpp>
#include <humanpt/pipeline.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace humanpt;
namespace fs = std::filesystem;

namespace {

const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";
const fs::path kDir = fs::temp_directory_path() / ("humanpt_remote_loop_" + std::to_string(getpid()));

std::string write(const YAML::Node& root, const std::string& name) {
  fs::create_directories(kDir);
  YAML::Emitter out;
  out << root;
  const fs::path file = kDir / name;
  std::ofstream(file) << out.c_str();
  return file.string();
}

// A short circle: 25 state vectors (250 cycles, 7 s simulated).
YAML::Node short_circle(const std::string& file) {
  YAML::Node root = YAML::LoadFile(kConfigs + file);
  root["plugins"]["search_path"].push_back(HUMANPT_PLUGIN_DIR);
  root["run"]["samples"] = 25;
  root["run"].remove("out");
  return root;
}

SessionSummary run(const std::string& config, const std::string& out) {
  return humanpt::test::run_session(config, (kDir / out).string());
}

// The robot of a shipped robot-server config, loaded here, with the server's settings on a free loopback
// port. The test starts the server thread itself: it may first use the robot directly.
struct ServedRobot {
  ServedRobot(const std::string& shipped, const std::string& name)
      : config(Config::load(write(loopback(shipped), name))), plugins(config), robot(plugins.robot()) {}
  remote::ServerParams params() const { return remote::ServerParams::from_config(config); }

  static YAML::Node loopback(const std::string& shipped) {
    YAML::Node root = YAML::LoadFile(kConfigs + shipped);
    root["plugins"]["search_path"].push_back(HUMANPT_PLUGIN_DIR);
    root["server"]["bind"] = "tcp://127.0.0.1:*";
    return root;
  }
  Config config;
  PluginSet plugins;
  Owned<RobotInterface> robot;
};

// The short circle through remote_robot, connected to `endpoint`.
YAML::Node remote_circle(const std::string& endpoint) {
  YAML::Node root = short_circle("remote_circle.yaml");
  root["remote"]["endpoint"] = endpoint;
  return root;
}

}  // namespace

TEST(RemoteClosedLoop, CircleThroughTheServerMatchesTheDirectRun) {
  const SessionSummary direct = run(write(short_circle("sim_circle.yaml"), "direct.yaml"), "direct");

  ServedRobot sim("robot_server_sim.yaml", "server.yaml");
  test::ServerThread server(*sim.robot, sim.params());
  const SessionSummary remote = run(write(remote_circle(server.endpoint()), "remote.yaml"), "remote");

  ASSERT_EQ(remote.samples, 25u);
  ASSERT_EQ(remote.cycles, direct.cycles);
  EXPECT_EQ(remote.tracking.lost_cycles, 0u);
  EXPECT_EQ(remote.limit_violations, 0u);
  ASSERT_EQ(remote.error_mm_per_cycle.size(), direct.error_mm_per_cycle.size());
  double max_diff_mm = 0;
  for (std::size_t i = 0; i < remote.error_mm_per_cycle.size(); ++i)
    max_diff_mm = std::max(max_diff_mm, std::abs(remote.error_mm_per_cycle[i] - direct.error_mm_per_cycle[i]));
  std::printf("remote vs direct: %zu cycles, max |servo error difference| %.3g mm, MAE y %.6f vs %.6f mm\n",
              remote.error_mm_per_cycle.size(), max_diff_mm, remote.score.table->mae[1], direct.score.table->mae[1]);
  EXPECT_LE(max_diff_mm, 1e-9);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(remote.score.table->mae[k], direct.score.table->mae[k], 1e-9) << "axis " << k;
    EXPECT_NEAR(remote.score.table->max_e[k], direct.score.table->max_e[k], 1e-9) << "axis " << k;
  }
  EXPECT_NEAR(remote.final_error_mm, direct.final_error_mm, 1e-9);
  EXPECT_LE(remote.max_flange_linear_mm_s, 100.0 * 1.02);
  EXPECT_EQ(server.server().stats().watchdog_stops, 0u);
  fs::remove_all(kDir);
}

// The paper's two-PC layout end to end: remote_robot <-> RobotServer <-> puma_alter <-> pty <->
// alter_emulator <-> ODE. The ALTER wire rounds the corrections (1e-3 mm, 1e-5 deg), so the runs agree
// closely but not bit for bit: per axis MAE within max(2x, +0.01) of the direct run, as for ALTER alone.
TEST(RemoteClosedLoop, CircleThroughTheServerAndTheAlterEmulator) {
  const SessionSummary direct = run(write(short_circle("sim_circle.yaml"), "direct2.yaml"), "direct2");

  ServedRobot alter("robot_server_alter.yaml", "server_alter.yaml");
  test::ServerThread server(*alter.robot, alter.params());
  const SessionSummary remote = run(write(remote_circle(server.endpoint()), "remote_alter.yaml"), "remote_alter");

  ASSERT_EQ(remote.samples, 25u);
  EXPECT_EQ(remote.tracking.lost_cycles, 0u);
  EXPECT_EQ(remote.limit_violations, 0u);
  EXPECT_LE(remote.max_flange_linear_mm_s, 100.0 * 1.02);
  for (int k = 0; k < 6; ++k)
    EXPECT_LE(remote.score.table->mae[k], std::max(2 * direct.score.table->mae[k], direct.score.table->mae[k] + 0.01)) << "axis " << k;
  fs::remove_all(kDir);
}

// The served arm's kinematics through the link: the host's dry run of a replay and the station checks
// of calibrate-cell / check-cell use them before anything moves, so a remote cell can replay. Doubles
// cross the wire bit-exactly, so every answer equals the served arm's own.
TEST(RemoteClosedLoop, KinematicsThroughTheServerEqualTheServedArms) {
  ServedRobot served("robot_server_sim.yaml", "server_kin.yaml");
  RobotInterface* sim = served.robot.get();
  ASSERT_EQ(sim->start(), RobotStatus::Ok);
  const ArmKinematics* direct = sim->arm_kinematics();
  ASSERT_NE(direct, nullptr);
  RobotState home;
  ASSERT_EQ(sim->read(home), RobotStatus::Ok);
  test::ServerThread server(*sim, served.params());

  const Config client_config = Config::load(write(remote_circle(server.endpoint()), "remote_kin.yaml"));
  const PluginSet client_plugins(client_config);
  auto client = client_plugins.robot();
  // Known before start(): calibrate-cell checks the stations' reach before it starts the robot.
  ASSERT_NE(client->arm_kinematics(), nullptr);
  ASSERT_EQ(client->start(), RobotStatus::Ok) << client->last_error();
  const ArmKinematics* remote = client->arm_kinematics();
  ASSERT_NE(remote, nullptr);
  ASSERT_EQ(remote->joint_count(), direct->joint_count());

  std::srand(7);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(home.q_rad.data(), Eigen::Index(home.q_rad.size()));
  ASSERT_EQ(q0.size(), direct->joint_count());
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd q = q0 + 0.4 * Eigen::VectorXd::Random(q0.size());
    EXPECT_TRUE(remote->forward(q).matrix() == direct->forward(q).matrix()) << i;
    EXPECT_EQ(remote->limit_margin_rad(q), direct->limit_margin_rad(q)) << i;
    EXPECT_EQ(remote->manipulability(q), direct->manipulability(q)) << i;
    const Pose target = direct->forward(q);
    const auto a = remote->inverse(target, q0), b = direct->inverse(target, q0);
    ASSERT_EQ(a.has_value(), b.has_value()) << i;
    if (a) EXPECT_TRUE(*a == *b) << i;
  }
  Pose far = home.wTf;
  far.translation().x() += 10000;  // 10 m away: out of reach on both sides
  EXPECT_FALSE(direct->inverse(far, q0).has_value());
  EXPECT_FALSE(remote->inverse(far, q0).has_value());

  // A replay's dry run through the link: 100 mm along x from the arm's pose, checked every 10 mm.
  std::vector<calibration::PathSample> path;
  for (int i = 0; i <= 10; ++i) {
    Pose p = home.wTf;
    p.translation().x() += 10.0 * i;
    path.push_back({double(i), to_state(p)});
  }
  const calibration::PathGeometry g(path);
  std::vector<ArmKinematics::JointVector> qa, qb;
  const calibration::ReachLimits limits;
  const auto fa = calibration::dry_run(g, Pose::Identity(), *remote, q0, limits, &qa);
  const auto fb = calibration::dry_run(g, Pose::Identity(), *direct, q0, limits, &qb);
  ASSERT_FALSE(fb.has_value()) << calibration::describe(*fb);
  ASSERT_FALSE(fa.has_value()) << calibration::describe(*fa);
  ASSERT_EQ(qa.size(), qb.size());
  for (std::size_t i = 0; i < qa.size(); ++i) EXPECT_TRUE(qa[i] == qb[i]) << i;
  client->stop();
  fs::remove_all(kDir);
}
