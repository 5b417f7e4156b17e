// humanpt robot-server: hosts the config's robot plugin and serves it over ZeroMQ (docs/remote.md)
// until SIGINT or SIGTERM; the robot is stopped on the way out.
#include "commands.hpp"

#include <humanpt/config.hpp>
#include <humanpt/pipeline.hpp>

#include <humanpt/remote/robot_server.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

namespace humanpt::cli {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

int serve(const std::string& config_file) {
  const Config config = Config::load(config_file);
  const PluginSet plugins(config);
  const remote::ServerParams params = remote::ServerParams::from_config(config);
  auto robot = plugins.robot();
  remote::RobotServer server(*robot, params);
  std::cerr << "robot-server: serving " << config.section("plugins").get<std::string>("robot", "?") << " on "
            << server.endpoint() << " (CURVE " << (server.auth_enabled() ? "on" : "off") << ", limits "
            << params.max_linear_mm_s << " mm/s " << params.max_angular_deg_s << " deg/s, watchdog "
            << params.watchdog_cycles << " cycles of " << robot->period_s() * 1000 << " ms)" << std::endl;
  g_stop = false;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  try {
    server.run(g_stop);  // throws only when its socket cannot be bound again after an error
  } catch (...) {
    robot->stop();
    throw;
  }
  robot->stop();
  const auto s = server.stats();
  std::cerr << "robot-server: stopped after " << s.requests << " requests (" << s.commands << " commands, "
            << s.clamped << " clamped, " << s.bad_requests << " refused, " << s.watchdog_stops
            << " watchdog stops, " << s.refused_clients << " clients refused, " << s.socket_resets
            << " socket resets)" << std::endl;
  return 0;
}

}  // namespace

void add_robot_server_command(CLI::App& app, int& exit_code) {
  auto config = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("robot-server", "Serve the config's robot plugin over ZeroMQ (docs/remote.md)");
  cmd->add_option("--config", *config, "YAML config (plugins.robot, robot, server)")->required();
  cmd->callback([config, &exit_code] { exit_code = serve(*config); });
}

}  // namespace humanpt::cli
