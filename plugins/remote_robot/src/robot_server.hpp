#pragma once
// Serves one RobotInterface over ZeroMQ REP (schema.hpp). The server, not the client, enforces the
// speed limits and the watchdog: every command is saturated before it reaches the robot, and when no
// command arrives for watchdog_cycles periods the robot is stopped until a client commands again.
#include "schema.hpp"

#include <humanpt/interfaces.hpp>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace humanpt {
class Config;
}

namespace humanpt::remote {

/// The `server` config section.
struct ServerParams {
  std::string bind = "tcp://127.0.0.1:5555";
  double max_linear_mm_s = 100;
  double max_angular_deg_s = 60;
  int watchdog_cycles = 10;          ///< periods without a command before the robot is stopped
  bool require_auth = false;         ///< CURVE even on loopback (tests); forced on for other addresses
  std::string secret_key_file;       ///< the server's CURVE secret key (humanpt keygen)
  std::vector<std::string> allowed_client_key_files;  ///< public keys of the clients let in
  /// @throws ConfigError naming the key: unknown key, bad value, a non-loopback bind without keys,
  /// require_auth without keys, an unreadable or malformed key file.
  static ServerParams from_config(const Config& config);
};

/// True for tcp://127.x.x.x:PORT (numeric), tcp://localhost, tcp://[::1], tcp://lo, ipc:// and inproc://.
bool is_loopback(const std::string& endpoint);

struct ServerStats {
  std::uint64_t requests = 0, commands = 0, clamped = 0, bad_requests = 0, watchdog_stops = 0;
  std::uint64_t refused_clients = 0;
};

class RobotServer {
 public:
  /// Binds the endpoint (and the ZAP handler when CURVE is on). The robot must outlive the server.
  /// @throws ConfigError when the params are unsafe, InputError when the endpoint cannot be bound.
  RobotServer(RobotInterface& robot, const ServerParams& params);
  ~RobotServer();
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  /// Serves until `stop` becomes true (checked every period). Call from one thread only.
  void run(const std::atomic<bool>& stop);
  /// One request, without the socket (what run() does for each message).
  Reply handle(const Request& request);
  /// The bound endpoint, with the port chosen by the system for "tcp://127.0.0.1:*".
  std::string endpoint() const;
  ServerStats stats() const;
  bool auth_enabled() const;

 private:
  void watchdog();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace humanpt::remote
