#pragma once
// The client side: a RobotInterface whose robot runs in `humanpt robot-server`, over ZeroMQ REQ. Every
// call waits at most its timeout; on a timeout the REQ socket is closed and recreated (a REQ socket
// that lost its reply is stuck otherwise), the call returns Fault, and the next call tries again.
#include <humanpt/remote/schema.hpp>

#include <humanpt/interfaces.hpp>
#include <humanpt/robot_link.hpp>

#include <chrono>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace humanpt {
class Config;
struct ComponentContext;
}

namespace humanpt::remote {

/// The `remote` config section.
struct RemoteParams {
  std::string endpoint = "tcp://127.0.0.1:5555";
  int timeout_ms = 1000;            ///< read and command
  int slow_timeout_ms = 10000;      ///< start, stop and place_flange (inverse kinematics on the server)
  double period_s = 0.028;          ///< until start() reports the served robot's period
  std::string secret_key_file;      ///< this client's CURVE secret key; empty: no CURVE
  std::string server_key_file;      ///< the server's public key
  /// @throws ConfigError naming the key (unknown key, bad value, unreadable key file, half the keys).
  static RemoteParams from_config(const Config& config);
};

class RemoteRobot;

/// The served robot's ArmKinematics, asked over the link (one round trip a call, within timeout_ms).
/// It never moves the arm. A call the link cannot answer throws InputError naming the endpoint: a lost
/// link must not read as "unreachable" (nullopt) or as a joint far from its limit.
class RemoteKinematics final : public ArmKinematics {
 public:
  RemoteKinematics(RemoteRobot& robot, int joints) : robot_(&robot), joints_(joints) {}
  int joint_count() const override { return joints_; }
  Pose forward(const JointVector& q_rad) const override;
  std::optional<JointVector> inverse(const Pose& wTf, const JointVector& seed_rad) const override;
  double limit_margin_rad(const JointVector& q_rad) const override;
  double manipulability(const JointVector& q_rad) const override;

 private:
  RemoteRobot* robot_;
  int joints_;
};

class RemoteRobot final : public RobotInterface, public SimulatedRobot, public RobotLink {
 public:
  explicit RemoteRobot(const RemoteParams& params);
  explicit RemoteRobot(const ComponentContext& ctx);
  ~RemoteRobot() override;

  /// Starts the served robot and learns its period, whether it is simulated and whether it offers
  /// arm kinematics.
  RobotStatus start() override;
  /// The served robot's state (its kStaleState passed on). Also sets kStaleState when the round trip
  /// took longer than one period; when no state came back (timeout, bad reply, Fault), returns Fault
  /// with the last state received (if any) flagged kStaleState.
  RobotStatus read(RobotState& state) override;
  /// The server saturates fV to its own limits before the robot sees it.
  RobotStatus command(const FlangeTwist& fV) override;
  void stop() override;
  double period_s() const override { return period_s_; }
  std::string last_error() const override { return last_error_; }
  /// Non-null once start() reported a simulated served robot.
  SimulatedRobot* simulated_robot() override { return simulated_ ? this : nullptr; }
  bool place_flange(const Pose& wTf) override;
  /// Non-null when the served robot offers ArmKinematics (RemoteKinematics). Asked of the server on the
  /// first call (hosts check a station set's reach before start()) and again by start(); null while the
  /// server cannot be reached (the host then refuses to move the robot).
  const ArmKinematics* arm_kinematics() const override;
  /// The socket's state (RobotLink): endpoint, answered or not, round trip, requests, replies,
  /// timeouts, bad and stale replies, reconnects.
  const RobotLink* link() const override { return this; }
  void link_state(RobotLinkState& out) const override;

  /// How many times the socket was recreated after a timeout or a bad reply.
  std::uint64_t reconnects() const { return reconnects_; }
  const RemoteParams& params() const { return p_; }

 private:
  friend class RemoteKinematics;
  /// One kinematics round trip; @throws InputError when no Ok reply came back.
  Reply kinematics_call(KinematicsOp op, const ArmKinematics::JointVector& q_rad, const Pose& wTf);
  std::optional<Reply> call(Request request, int timeout_ms);
  void reset_socket(const std::string& why);

  RemoteParams p_;
  struct Zmq;
  std::unique_ptr<Zmq> zmq_;
  std::uint32_t seq_ = 0;
  double period_s_;
  bool simulated_ = false;
  bool reconnecting_ = false;
  std::uint64_t reconnects_ = 0;
  std::uint64_t requests_ = 0, replies_ = 0, timeouts_ = 0, bad_replies_ = 0, stale_replies_ = 0;
  bool answered_ = false;                                // the last call got its own reply
  double round_trip_s_ = -1;                             // of the last answered call (< 0: none yet)
  std::chrono::steady_clock::time_point reply_time_{};  // when it came
  std::string last_error_;
  std::optional<RobotState> last_state_;  // the last state a read received
  bool ask_kinematics();  // the info request; false when unanswered
  std::optional<RemoteKinematics> kinematics_;
  bool kinematics_known_ = false;
};

}  // namespace humanpt::remote
