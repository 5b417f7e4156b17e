#include <humanpt/log.hpp>
#include <humanpt/remote/robot_server.hpp>

#include <humanpt/remote/curve_keys.hpp>

#include <humanpt/errors.hpp>
#include <humanpt/servo.hpp>

#include <zmq.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <set>
#include <thread>

namespace humanpt::remote {

using Clock = std::chrono::steady_clock;

namespace {

// Refusals: the first 5 of an incident in full, then one summary per 10 s.
constexpr int kLogBurst = 5;
constexpr double kLogInterval_s = 10;

void default_sink(const std::string& line) { logging::warn(line); }

}  // namespace

struct RobotServer::Impl {
  RobotInterface* robot = nullptr;
  ServerParams p;
  LogSink log;
  zmq::context_t ctx;
  zmq::socket_t socket;
  zmq::socket_t zap;
  std::thread zap_thread;
  std::atomic<bool> zap_stop{false};
  std::set<std::string> allowed;  // 32-byte binary public keys
  std::string secret_z85;         // the server's CURVE secret key; empty: no CURVE
  std::string endpoint;           // as bound (the system's port for ":*"), for rebinding after an error
  bool moving = false;            // commanded since the last stop
  bool last_clamped = false;
  Clock::time_point last_command = Clock::now();
  std::atomic<std::uint64_t> requests{0}, commands{0}, clamped{0}, bad{0}, watchdog_stops{0}, refused{0}, resets{0};
  RateLimitedLog bad_log, refused_log, error_log;  // bad_log, error_log: the serve thread's; refused_log: the ZAP thread's

  explicit Impl(LogSink sink)
      : log(sink ? std::move(sink) : LogSink(default_sink)),
        bad_log("robot-server: ", "refused requests", kLogBurst, kLogInterval_s, log),
        refused_log("robot-server: ", "refused clients", kLogBurst, kLogInterval_s, log),
        error_log("robot-server: ", "socket errors", kLogBurst, kLogInterval_s, log) {}

  void make_socket() {
    socket = zmq::socket_t(ctx, zmq::socket_type::rep);
    socket.set(zmq::sockopt::linger, 0);
    // Per frame: a longer one makes libzmq drop the connection before anything is decoded.
    socket.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(kHeaderBytes + kMaxPayloadBytes));
    if (p.bind.rfind("tcp://[", 0) == 0) socket.set(zmq::sockopt::ipv6, 1);  // [::1] needs it
    if (!secret_z85.empty()) {
      socket.set(zmq::sockopt::curve_server, 1);
      zmq_setsockopt(socket.handle(), ZMQ_CURVE_SECRETKEY, secret_z85.c_str(), 41);
      socket.set(zmq::sockopt::zap_domain, "humanpt");
    }
  }

  // RFC 27 (ZAP): let a CURVE client in only when its public key is one of allowed_clients. Every
  // request gets a reply (a REP socket that skips one is stuck); nothing escapes the thread.
  void serve_zap() {
    while (!zap_stop) {
      try {
        refused_log.tick();
        zmq::pollitem_t item{zap.handle(), 0, ZMQ_POLLIN, 0};
        zmq::poll(&item, 1, std::chrono::milliseconds(50));
        if (!(item.revents & ZMQ_POLLIN)) continue;
        std::vector<zmq::message_t> f;
        do {
          f.emplace_back();
          if (!zap.recv(f.back(), zmq::recv_flags::dontwait)) break;
        } while (f.back().more());
        const bool well_formed = f.size() >= 6;
        const std::string mechanism = well_formed ? f[5].to_string() : "";
        const bool ok = mechanism == "CURVE" && f.size() >= 7 && allowed.count(f[6].to_string()) > 0;
        if (!ok) {
          ++refused;
          char z85[41] = {};
          if (f.size() >= 7 && f[6].size() == 32) zmq_z85_encode(z85, f[6].data<std::uint8_t>(), 32);
          const std::string who = well_formed ? f[3].to_string() : "?";
          // p.bind, not endpoint: endpoint is written by the serving thread (after bind, on a rebind).
          refused_log.event("refused client " + who + " on " + p.bind + ": " +
                            (!well_formed ? std::string("malformed ZAP request")
                             : mechanism != "CURVE" ? "mechanism " + mechanism + ", expected CURVE"
                                                    : std::string("public key ") + z85 + " is not in server.allowed_clients"));
        }
        const char* status = ok ? "200" : well_formed ? "400" : "500";
        const std::string text = ok ? "OK" : "unknown client key";
        zap.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
        if (f.size() >= 2) zap.send(f[1], zmq::send_flags::sndmore);
        else zap.send(zmq::buffer(std::string()), zmq::send_flags::sndmore);
        zap.send(zmq::buffer(std::string(status)), zmq::send_flags::sndmore);
        zap.send(zmq::buffer(text), zmq::send_flags::sndmore);
        zap.send(zmq::buffer(std::string()), zmq::send_flags::sndmore);
        zap.send(zmq::buffer(std::string()), zmq::send_flags::none);
      } catch (const std::exception& e) {
        if (zap_stop) break;
        log("robot-server: ZAP handler: " + std::string(e.what()) + "; its socket is recreated");
        try {  // a fresh REP socket is in the receiving state again
          zap = zmq::socket_t(ctx, zmq::socket_type::rep);
          zap.bind("inproc://zeromq.zap.01");
        } catch (const std::exception&) {
          std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
      }
    }
    refused_log.flush();
  }
};

RobotServer::RobotServer(RobotInterface& robot, const ServerParams& p, LogSink log)
    : impl_(std::make_unique<Impl>(std::move(log))) {
  Impl& m = *impl_;
  m.robot = &robot;
  m.p = p;
  const bool curve = !p.secret_key_file.empty();
  if (!is_loopback(p.bind) && !curve)
    throw ConfigError("server.bind " + p.bind + ": not loopback, refusing to serve without CURVE keys");
  if (p.require_auth && !curve) throw ConfigError("server.require_auth: true needs server.secret_key_file");
  if (curve) {
    m.secret_z85 = read_secret_key_file(p.secret_key_file);
    for (const auto& f : p.allowed_client_key_files) {
      std::string raw(32, '\0');
      zmq_z85_decode(reinterpret_cast<std::uint8_t*>(raw.data()), read_key_file(f).c_str());
      m.allowed.insert(raw);
    }
    // The handler must be bound before the server socket, or libzmq lets every client in.
    m.zap = zmq::socket_t(m.ctx, zmq::socket_type::rep);
    m.zap.bind("inproc://zeromq.zap.01");
    m.zap_thread = std::thread([&m] { m.serve_zap(); });
  }
  const std::string address = bind_address(p.bind);
  try {
    m.make_socket();
    m.socket.bind(address);
  } catch (const zmq::error_t& e) {
    m.zap_stop = true;
    if (m.zap_thread.joinable()) m.zap_thread.join();
    throw InputError("robot-server: cannot bind " + p.bind + (address != p.bind ? " (as " + address + ")" : "") + ": " +
                     e.what());
  }
  m.endpoint = m.socket.get(zmq::sockopt::last_endpoint);
}

RobotServer::~RobotServer() {
  impl_->zap_stop = true;
  if (impl_->zap_thread.joinable()) impl_->zap_thread.join();
}

std::string RobotServer::endpoint() const { return impl_->endpoint; }
bool RobotServer::auth_enabled() const { return !impl_->p.secret_key_file.empty(); }

ServerStats RobotServer::stats() const {
  const Impl& m = *impl_;
  return {m.requests, m.commands, m.clamped, m.bad, m.watchdog_stops, m.refused, m.resets};
}

namespace {

// Answers a kinematics request from the served robot's ArmKinematics (which never moves it).
void kinematics(const RobotInterface& robot, const Request& q, Reply& r) {
  r.kin_op = q.kin_op;
  const ArmKinematics* arm = robot.arm_kinematics();
  if (q.kin_op == KinematicsOp::Info) {
    r.has_kinematics = arm != nullptr;
    r.joint_count = arm ? arm->joint_count() : 0;
    return;
  }
  if (!arm) {
    r.status = RobotStatus::Fault;
    r.error = "kinematics: the served robot offers no arm kinematics";
    return;
  }
  if (static_cast<int>(q.q_rad.size()) != arm->joint_count()) {
    r.status = RobotStatus::Fault;
    r.error = "kinematics: " + std::to_string(q.q_rad.size()) + " joints given, the served arm has " +
              std::to_string(arm->joint_count());
    return;
  }
  const Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(q.q_rad.data(), static_cast<Eigen::Index>(q.q_rad.size()));
  switch (q.kin_op) {
    case KinematicsOp::Info: break;
    case KinematicsOp::Forward: r.kin_wTf = arm->forward(qv); break;
    case KinematicsOp::Inverse:
      if (const auto sol = arm->inverse(q.wTf, qv)) {
        r.reached = true;
        r.q_rad.assign(sol->data(), sol->data() + sol->size());
      }
      break;
    case KinematicsOp::LimitMargin: r.value = arm->limit_margin_rad(qv); break;
    case KinematicsOp::Manipulability: r.value = arm->manipulability(qv); break;
  }
  // The reply must decode: a non-finite answer is the served robot's fault, said as such.
  bool finite = r.kin_wTf.matrix().allFinite() && std::isfinite(r.value);
  for (double v : r.q_rad) finite = finite && std::isfinite(v);
  if (!finite) {
    r = Reply{r.type, r.seq};
    r.kin_op = q.kin_op;
    r.status = RobotStatus::Fault;
    r.error = "kinematics: the served arm returned a non-finite number";
  }
}

}  // namespace

Reply RobotServer::handle(const Request& q) {
  Impl& m = *impl_;
  RobotInterface& robot = *m.robot;
  Reply r;
  r.type = q.type, r.seq = q.seq;
  ++m.requests;
  try {  // the plugin boundary: nothing a robot throws gets past here
    switch (q.type) {
      case MsgType::Start:
        r.status = robot.start();
        r.period_s = robot.period_s();
        r.simulated = robot.simulated_robot() != nullptr;
        m.moving = false;
        break;
      case MsgType::Read:
        r.status = robot.read(r.state);
        if (m.last_clamped) r.state.flags |= kSpeedClamped;
        break;
      case MsgType::Command: {
        const double max_rad_s = m.p.max_angular_deg_s * M_PI / 180;
        const FlangeTwist fV = saturate(q.twist, m.p.max_linear_mm_s, max_rad_s);
        m.last_clamped = q.twist.v_mm_s.norm() > m.p.max_linear_mm_s * (1 + 1e-12) ||
                         q.twist.w_rad_s.norm() > max_rad_s * (1 + 1e-12);
        if (m.last_clamped) ++m.clamped;
        ++m.commands;
        if (!m.moving && m.watchdog_stops > 0) m.log("robot-server: command received, robot moving again");
        m.moving = true;
        m.last_command = Clock::now();
        r.status = robot.command(fV);
        break;
      }
      case MsgType::Stop:
        robot.stop();
        m.moving = false;
        break;
      case MsgType::PlaceFlange:
        if (SimulatedRobot* sim = robot.simulated_robot()) {
          r.placed = sim->place_flange(q.wTf);
        } else {
          r.status = RobotStatus::Fault;
          r.error = "place_flange: the served robot is not simulated";
        }
        break;
      case MsgType::Kinematics:
        kinematics(robot, q, r);
        break;
    }
  } catch (const std::exception& e) {
    r.status = RobotStatus::Fault;
    r.error = std::string(to_string(q.type)) + ": robot threw: " + e.what();
    robot.stop();
    m.moving = false;
  }
  if (r.status != RobotStatus::Ok && r.error.empty()) r.error = robot.last_error();
  return r;
}

std::vector<std::uint8_t> RobotServer::answer(const std::vector<FrameView>& frames) {
  Impl& m = *impl_;
  std::string why;
  if (frames.size() == 1) {
    const auto d = decode_request(frames[0].data, frames[0].size);
    if (d.value) return encode(handle(*d.value));
    why = d.message;
  } else {
    std::size_t bytes = 0;
    for (const auto& f : frames) bytes += f.size;
    why = "a message of " + std::to_string(frames.size()) + " frames (" + std::to_string(bytes) +
          " bytes): expected one frame holding one request";
  }
  ++m.bad;
  m.bad_log.event("refused request on " + m.endpoint + ": " + why);
  Reply r;
  r.type = MsgType::Stop;  // the reply without a body; seq 0 marks "not your request"
  r.status = RobotStatus::Fault;
  r.error = "robot-server " + m.endpoint + ": refused request: " + why;
  return encode(r);
}

void RobotServer::watchdog() {
  Impl& m = *impl_;
  if (!m.moving) return;
  const double period_s = m.robot->period_s();
  const double idle_s = std::chrono::duration<double>(Clock::now() - m.last_command).count();
  if (idle_s < m.p.watchdog_cycles * period_s) return;
  m.robot->stop();
  m.moving = false;
  ++m.watchdog_stops;
  m.log("robot-server: watchdog: no command for " + std::to_string(m.p.watchdog_cycles) + " cycles (" +
        std::to_string(std::lround(idle_s * 1000)) + " ms) on " + m.endpoint +
        "; robot stopped until a client commands again");
}

void RobotServer::reset_socket(const std::string& why) {
  Impl& m = *impl_;
  // Something unexpected: the arm holds first, then the socket starts over in the receiving state.
  if (m.moving) m.robot->stop(), m.moving = false;
  ++m.resets;
  m.error_log.event("socket error on " + m.endpoint + ": " + why + "; robot stopped, socket recreated");
  m.socket.close();
  const std::string address = bind_address(m.endpoint);
  for (int attempt = 0;; ++attempt) {  // the old socket's port is released asynchronously
    try {
      m.make_socket();
      m.socket.bind(address);
      return;
    } catch (const zmq::error_t& e) {
      if (attempt >= 100) throw InputError("robot-server: cannot bind " + m.endpoint + " again: " + e.what());
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
}

void RobotServer::serve_one() {
  Impl& m = *impl_;
  // All frames of a message arrive together; each frame's own flag says whether another follows.
  std::vector<zmq::message_t> msg(1);
  if (!m.socket.recv(msg.back(), zmq::recv_flags::dontwait)) return;
  while (msg.back().more()) {
    msg.emplace_back();
    if (!m.socket.recv(msg.back(), zmq::recv_flags::dontwait)) {
      reset_socket("the rest of a " + std::to_string(msg.size() - 1) + "-frame message did not arrive");
      return;
    }
  }
  std::vector<FrameView> frames;
  frames.reserve(msg.size());
  for (const auto& f : msg) frames.push_back({f.data<std::uint8_t>(), f.size()});
  const auto bytes = answer(frames);
  // REP routes the reply to the asker or drops it (peer gone, its queue full); it never blocks.
  if (!m.socket.send(zmq::buffer(bytes), zmq::send_flags::dontwait)) reset_socket("the reply could not be queued");
}

void RobotServer::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  const auto poll_ms = std::chrono::milliseconds(std::max(1L, std::lround(m.robot->period_s() * 1000)));
  while (!stop) {
    try {
      zmq::pollitem_t item{m.socket.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, poll_ms);
      if (item.revents & ZMQ_POLLIN) serve_one();
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) reset_socket(e.what());
    } catch (const InputError&) {
      throw;  // reset_socket could not bind again: the robot is stopped, the caller reports it
    } catch (const std::exception& e) {  // e.g. bad_alloc: the request is lost, the server is not
      reset_socket(e.what());
    }
    m.bad_log.tick(), m.error_log.tick();
    watchdog();
  }
  m.bad_log.flush(), m.error_log.flush();
  if (m.moving) m.robot->stop();
}

}  // namespace humanpt::remote
