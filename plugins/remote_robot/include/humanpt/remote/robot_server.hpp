#pragma once
// Serves one RobotInterface over ZeroMQ REP (schema.hpp). The server, not the client, enforces the
// speed limits and the watchdog: every command is saturated before it reaches the robot, and when no
// command arrives for watchdog_cycles periods the robot is stopped until a client commands again.
// Whatever a socket delivers (multipart, empty, oversized, malformed, floods) is answered or dropped;
// nothing but a decoded, saturated command reaches the robot, and nothing ends the serve loop but `stop`.
// Public API of remote_robot: `humanpt robot-server` (apps/humanpt), the tests and the fuzzer serve with it.
#include <humanpt/remote/rate_limited_log.hpp>
#include <humanpt/remote/schema.hpp>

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
  /// @throws ConfigError naming the key: unknown key, bad value, a non-loopback bind (ipc:// included)
  /// without keys, require_auth without keys, an unreadable or malformed key file, a secret key file
  /// whose mode gives group or others access.
  static ServerParams from_config(const Config& config);
};

/// True for tcp://127.x.x.x:PORT (numeric), tcp://localhost, tcp://[::1], tcp://lo and inproc:// (this
/// process only). False for ipc:// (any local process, of any user for an abstract socket, can reach it).
bool is_loopback(const std::string& endpoint);

/// The endpoint handed to zmq bind: libzmq binds interfaces and numeric addresses but does not resolve
/// host names, so tcp://localhost:PORT becomes tcp://127.0.0.1:PORT. Others are returned unchanged.
std::string bind_address(const std::string& endpoint);

/// One received frame (bytes owned by the caller).
struct FrameView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

struct ServerStats {
  std::uint64_t requests = 0, commands = 0, clamped = 0, bad_requests = 0, watchdog_stops = 0;
  std::uint64_t refused_clients = 0;
  std::uint64_t socket_resets = 0;  ///< the REP socket was recreated after an error it could not recover from
};

class RobotServer {
 public:
  /// Binds the endpoint (and the ZAP handler when CURVE is on). The robot must outlive the server.
  /// Refused requests and refused clients go to `log` (default stderr), at a bounded rate.
  /// @throws ConfigError when the params are unsafe (non-loopback without CURVE, a secret key file
  /// readable by others), InputError when the endpoint cannot be bound.
  RobotServer(RobotInterface& robot, const ServerParams& params, LogSink log = {});
  ~RobotServer();
  RobotServer(const RobotServer&) = delete;
  RobotServer& operator=(const RobotServer&) = delete;

  /// Serves until `stop` becomes true (checked every period). Call from one thread only. Nothing a
  /// peer sends makes it return or throw; it throws InputError only when the socket, after an error,
  /// cannot be bound again (the robot is stopped first).
  void run(const std::atomic<bool>& stop);
  /// One message as the REP socket delivered it (its frames, envelope removed): the reply to send.
  /// A message of one frame holding a valid request is handled; anything else (no frame, several
  /// frames, bytes that do not decode) is refused with a Fault reply of type stop and seq 0, counted in
  /// bad_requests, logged at a bounded rate, and never reaches the robot. Does not throw.
  std::vector<std::uint8_t> answer(const std::vector<FrameView>& frames);
  /// One decoded request, without the socket (what answer() does with a valid one).
  Reply handle(const Request& request);
  /// Stops a moving robot after watchdog_cycles periods without a command (run() calls it each poll).
  void watchdog();
  /// The bound endpoint, with the port chosen by the system for "tcp://127.0.0.1:*".
  std::string endpoint() const;
  ServerStats stats() const;
  bool auth_enabled() const;

 private:
  void serve_one();
  void reset_socket(const std::string& why);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace humanpt::remote
