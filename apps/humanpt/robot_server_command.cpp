// humanpt robot-server: hosts the config's robot plugin and serves it over ZeroMQ (docs/remote.md)
// until SIGINT, SIGTERM or SIGHUP; the robot is stopped once on the way out, whatever ends the serving.
#include "commands.hpp"

#include <humanpt/config.hpp>
#include <humanpt/log.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/session/safety.hpp>

#include <humanpt/remote/robot_server.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>
#include <memory>

namespace humanpt::cli {
namespace {

std::atomic<bool> g_stop{false};
// Internal linkage: an extern "C" name could be interposed across libraries (see core/session/src/safety.cpp).
void server_stop_signal(int) { g_stop = true; }

int serve(const std::string& config_file) {
  const Config config = Config::load(config_file);
  const PluginSet plugins(config);
  const remote::ServerParams params = remote::ServerParams::from_config(config);
  auto robot = plugins.robot();
  remote::RobotServer server(*robot, params);
  std::ostringstream serving;
  serving << "robot-server: serving " << config.section("plugins").get<std::string>("robot", "?") << " on "
          << server.endpoint() << " (CURVE " << (server.auth_enabled() ? "on" : "off") << ", limits "
          << params.max_linear_mm_s << " mm/s " << params.max_angular_deg_s << " deg/s, watchdog "
          << params.watchdog_cycles << " cycles of " << robot->period_s() * 1000 << " ms)";
  logging::info(serving.str());
  g_stop = false;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, server_stop_signal);
  RobotStopGuard guard(*robot);  // stop() once, also when run() throws (its socket cannot be bound again)
  server.run(g_stop);
  if (!guard.stop().empty()) logging::error("robot-server: " + guard.error());
  const auto s = server.stats();
  std::ostringstream stopped;
  stopped << "robot-server: stopped after " << s.requests << " requests (" << s.commands << " commands, " << s.clamped
          << " clamped, " << s.bad_requests << " refused, " << s.watchdog_stops << " watchdog stops, "
          << s.refused_clients << " clients refused, " << s.socket_resets << " socket resets)";
  logging::info(stopped.str());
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
