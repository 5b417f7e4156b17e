#include "remote_robot.hpp"

#include <humanpt/log.hpp>
#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/plugin_api.hpp>

#include <zmq.hpp>

#include <chrono>
#include <iostream>
#include <limits>

namespace humanpt::remote {

RemoteParams RemoteParams::from_config(const Config& config) {
  RemoteParams p;
  const ConfigNode s = config.section("remote");
  if (!s.defined()) return p;
  s.check_keys({"endpoint", "timeout_ms", "slow_timeout_ms", "period_s", "secret_key_file", "server_key_file"});
  p.endpoint = s.get<std::string>("endpoint", p.endpoint);
  if (p.endpoint.find("://") == std::string::npos)
    s.child("endpoint").fail("expected a ZeroMQ endpoint such as tcp://127.0.0.1:5555, got \"" + p.endpoint + "\"");
  p.timeout_ms = s.get<int>("timeout_ms", p.timeout_ms);
  if (p.timeout_ms < 1) s.child("timeout_ms").fail("expected >= 1 ms");
  p.slow_timeout_ms = s.get<int>("slow_timeout_ms", p.slow_timeout_ms);
  if (p.slow_timeout_ms < 1) s.child("slow_timeout_ms").fail("expected >= 1 ms");
  p.period_s = s.get<double>("period_s", p.period_s);
  if (!(p.period_s > 0)) s.child("period_s").fail("expected > 0 s");
  if (s.has("secret_key_file")) p.secret_key_file = config.resolve_path(s.require<std::string>("secret_key_file"));
  if (s.has("server_key_file")) p.server_key_file = config.resolve_path(s.require<std::string>("server_key_file"));
  if (p.secret_key_file.empty() != p.server_key_file.empty())
    s.fail("CURVE needs both remote.secret_key_file and remote.server_key_file");
  if (!p.secret_key_file.empty()) read_secret_key_file(p.secret_key_file), read_key_file(p.server_key_file);
  return p;
}

struct RemoteRobot::Zmq {
  zmq::context_t ctx;
  std::optional<zmq::socket_t> socket;
};

RemoteRobot::RemoteRobot(const RemoteParams& params)
    : p_(params), zmq_(std::make_unique<Zmq>()), period_s_(params.period_s) {
  if (!p_.secret_key_file.empty()) {  // fail at start-up, not in the loop
    const std::string secret = read_secret_key_file(p_.secret_key_file);
    public_from_secret(secret, p_.secret_key_file);
    read_key_file(p_.server_key_file);
  }
}

RemoteRobot::RemoteRobot(const ComponentContext& ctx)
    : RemoteRobot(ctx.config ? RemoteParams::from_config(*ctx.config)
                             : throw ConfigError("remote_robot: created without a config")) {}

RemoteRobot::~RemoteRobot() = default;

void RemoteRobot::reset_socket(const std::string& why) {
  zmq_->socket.reset();  // linger 0: the unanswered request is dropped
  ++reconnects_;
  reconnecting_ = true;
  last_error_ = why;
  logging::warn("remote_robot: " + why + "; socket recreated, reconnecting (reconnect " + std::to_string(reconnects_) + ")");
}

std::optional<Reply> RemoteRobot::call(Request q, int timeout_ms) {
  q.seq = ++seq_;
  const std::string what = std::string(to_string(q.type)) + " #" + std::to_string(q.seq);
  answered_ = false;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (!zmq_->socket) {
      zmq::socket_t s(zmq_->ctx, zmq::socket_type::req);
      s.set(zmq::sockopt::linger, 0);
      if (!p_.secret_key_file.empty()) {
        const std::string secret = read_key_file(p_.secret_key_file);
        const std::string pub = public_from_secret(secret, p_.secret_key_file);
        const std::string server = read_key_file(p_.server_key_file);
        zmq_setsockopt(s.handle(), ZMQ_CURVE_SERVERKEY, server.c_str(), 41);
        zmq_setsockopt(s.handle(), ZMQ_CURVE_PUBLICKEY, pub.c_str(), 41);
        zmq_setsockopt(s.handle(), ZMQ_CURVE_SECRETKEY, secret.c_str(), 41);
      }
      s.connect(p_.endpoint);
      zmq_->socket.emplace(std::move(s));
    }
    zmq::socket_t& s = *zmq_->socket;
    s.set(zmq::sockopt::sndtimeo, timeout_ms);
    s.set(zmq::sockopt::rcvtimeo, timeout_ms);
    const auto bytes = encode(q);
    ++requests_;
    if (!s.send(zmq::buffer(bytes), zmq::send_flags::none)) {
      ++timeouts_;
      reset_socket("cannot send " + what + " to " + p_.endpoint + " within " + std::to_string(timeout_ms) + " ms");
      return std::nullopt;
    }
    zmq::message_t msg;
    if (!s.recv(msg)) {
      ++timeouts_;
      reset_socket("no reply from " + p_.endpoint + " to " + what + " within " + std::to_string(timeout_ms) + " ms");
      return std::nullopt;
    }
    ++replies_;
    const auto d = decode_reply(msg.data<std::uint8_t>(), msg.size());
    if (!d.value) {
      ++bad_replies_;
      reset_socket("bad reply from " + p_.endpoint + " to " + what + ": " + d.message);
      return std::nullopt;
    }
    if (d.value->seq != q.seq || d.value->type != q.type) {
      ++stale_replies_;
      last_error_ = d.value->error.empty() ? "reply from " + p_.endpoint + " does not match " + what : d.value->error;
      return std::nullopt;
    }
    answered_ = true;
    reply_time_ = std::chrono::steady_clock::now();
    round_trip_s_ = std::chrono::duration<double>(reply_time_ - t0).count();
    if (reconnecting_) {
      reconnecting_ = false;
      logging::info("remote_robot: reconnected to " + p_.endpoint + " after " + std::to_string(reconnects_) + " reconnect(s)");
    }
    if (d.value->status != RobotStatus::Ok) last_error_ = d.value->error;
    return d.value;
  } catch (const zmq::error_t& e) {
    reset_socket(p_.endpoint + ": " + what + ": " + e.what());
    return std::nullopt;
  }
}

void RemoteRobot::link_state(RobotLinkState& out) const {
  out.kind = LinkKind::Network;
  out.endpoint = p_.endpoint;
  out.connected = answered_;
  const bool any = round_trip_s_ >= 0;
  out.last_report_age_s = any ? std::chrono::duration<double>(std::chrono::steady_clock::now() - reply_time_).count()
                              : std::numeric_limits<double>::quiet_NaN();
  out.round_trip_s = any ? round_trip_s_ : std::numeric_limits<double>::quiet_NaN();
  out.sent = requests_;
  out.received = replies_;
  out.late = out.missed = out.bad_checksum = out.resyncs = 0;
  out.timeouts = timeouts_;
  out.bad_replies = bad_replies_;
  out.stale_replies = stale_replies_;
  out.reconnects = reconnects_;
  out.last_error = last_error_;
}

RobotStatus RemoteRobot::start() {
  Request q;
  q.type = MsgType::Start;
  const auto r = call(q, p_.slow_timeout_ms);
  if (!r) return RobotStatus::Fault;
  period_s_ = r->period_s;
  simulated_ = r->simulated;
  if (r->status == RobotStatus::Fault) return r->status;
  if (!ask_kinematics()) return RobotStatus::Fault;
  return r->status;
}

bool RemoteRobot::ask_kinematics() {
  Request k;  // does the served robot offer kinematics? (the host's dry runs and station checks need them)
  k.type = MsgType::Kinematics;
  k.kin_op = KinematicsOp::Info;
  const auto info = call(k, p_.slow_timeout_ms);
  if (!info || info->status == RobotStatus::Fault) return false;
  if (info->has_kinematics) kinematics_.emplace(*this, info->joint_count);
  else kinematics_.reset();
  kinematics_known_ = true;
  return true;
}

const ArmKinematics* RemoteRobot::arm_kinematics() const {
  // Asking does not change the robot, only what this client knows of it.
  if (!kinematics_known_) const_cast<RemoteRobot*>(this)->ask_kinematics();
  return kinematics_ ? &*kinematics_ : nullptr;
}

Reply RemoteRobot::kinematics_call(KinematicsOp op, const ArmKinematics::JointVector& q_rad, const Pose& wTf) {
  Request q;
  q.type = MsgType::Kinematics;
  q.kin_op = op;
  q.q_rad.assign(q_rad.data(), q_rad.data() + q_rad.size());
  q.wTf = wTf;
  const auto r = call(q, p_.timeout_ms);
  if (!r || r->status == RobotStatus::Fault || r->kin_op != op)
    throw InputError("remote_robot: kinematics from " + p_.endpoint + ": " +
                     (last_error_.empty() ? std::string("no answer") : last_error_));
  return *r;
}

Pose RemoteKinematics::forward(const JointVector& q_rad) const {
  return robot_->kinematics_call(KinematicsOp::Forward, q_rad, Pose::Identity()).kin_wTf;
}

std::optional<ArmKinematics::JointVector> RemoteKinematics::inverse(const Pose& wTf, const JointVector& seed_rad) const {
  const Reply r = robot_->kinematics_call(KinematicsOp::Inverse, seed_rad, wTf);
  if (!r.reached) return std::nullopt;
  return Eigen::Map<const JointVector>(r.q_rad.data(), static_cast<Eigen::Index>(r.q_rad.size()));
}

double RemoteKinematics::limit_margin_rad(const JointVector& q_rad) const {
  return robot_->kinematics_call(KinematicsOp::LimitMargin, q_rad, Pose::Identity()).value;
}

double RemoteKinematics::manipulability(const JointVector& q_rad) const {
  return robot_->kinematics_call(KinematicsOp::Manipulability, q_rad, Pose::Identity()).value;
}

RobotStatus RemoteRobot::read(RobotState& state) {
  Request q;
  q.type = MsgType::Read;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = call(q, p_.timeout_ms);
  const double round_trip_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r || r->status == RobotStatus::Fault) {  // nothing new: the last state received, said to be stale
    if (last_state_) state = *last_state_;
    state.flags |= kStaleState;
    return RobotStatus::Fault;
  }
  state = r->state;
  last_state_ = r->state;
  // The server read the robot somewhere within the round trip: longer than a period, the state may be too old.
  if (round_trip_s > period_s_) state.flags |= kStaleState;
  return r->status;
}

RobotStatus RemoteRobot::command(const FlangeTwist& fV) {
  Request q;
  q.type = MsgType::Command;
  q.twist = fV;
  if (!q.twist.v_mm_s.allFinite() || !q.twist.w_rad_s.allFinite()) {  // the schema refuses it; stay still instead
    q.twist = FlangeTwist{};
    last_error_ = "command: non-finite twist replaced by zero";
  }
  const auto r = call(q, p_.timeout_ms);
  return r ? r->status : RobotStatus::Fault;
}

void RemoteRobot::stop() {
  Request q;
  q.type = MsgType::Stop;
  call(q, p_.slow_timeout_ms);  // the server's watchdog stops the robot if this is lost
}

bool RemoteRobot::place_flange(const Pose& wTf) {
  Request q;
  q.type = MsgType::PlaceFlange;
  q.wTf = wTf;
  const auto r = call(q, p_.slow_timeout_ms);
  return r && r->status == RobotStatus::Ok && r->placed;
}

}  // namespace humanpt::remote
