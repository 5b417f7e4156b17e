#include "robot_server.hpp"

#include "curve_keys.hpp"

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

struct RobotServer::Impl {
  RobotInterface* robot = nullptr;
  ServerParams p;
  zmq::context_t ctx;
  zmq::socket_t socket;
  zmq::socket_t zap;
  std::thread zap_thread;
  std::atomic<bool> zap_stop{false};
  std::set<std::string> allowed;  // 32-byte binary public keys
  std::string endpoint;
  bool moving = false;            // commanded since the last stop
  bool last_clamped = false;
  Clock::time_point last_command = Clock::now();
  std::atomic<std::uint64_t> requests{0}, commands{0}, clamped{0}, bad{0}, watchdog_stops{0}, refused{0};

  // RFC 27 (ZAP): let a CURVE client in only when its public key is one of allowed_clients.
  void serve_zap() {
    while (!zap_stop) {
      zmq::pollitem_t item{zap.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(50));
      if (!(item.revents & ZMQ_POLLIN)) continue;
      std::vector<zmq::message_t> f;
      do {
        f.emplace_back();
        if (!zap.recv(f.back())) break;
      } while (f.back().more());
      if (f.size() < 6) continue;  // not a ZAP request; nothing sensible to answer
      const std::string mechanism = f[5].to_string();
      const bool ok = mechanism == "CURVE" && f.size() >= 7 && allowed.count(f[6].to_string()) > 0;
      if (!ok) {
        ++refused;
        char z85[41] = {};
        if (f.size() >= 7 && f[6].size() == 32) zmq_z85_encode(z85, f[6].data<std::uint8_t>(), 32);
        std::cerr << "robot-server: refused client " << f[3].to_string() << " on " << endpoint << ": "
                  << (mechanism != "CURVE" ? "mechanism " + mechanism + ", expected CURVE"
                                           : std::string("public key ") + z85 + " is not in server.allowed_clients")
                  << "\n";
      }
      const char* status = ok ? "200" : "400";
      const std::string text = ok ? "OK" : "unknown client key";
      zap.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
      zap.send(f[1], zmq::send_flags::sndmore);
      zap.send(zmq::buffer(std::string(status)), zmq::send_flags::sndmore);
      zap.send(zmq::buffer(text), zmq::send_flags::sndmore);
      zap.send(zmq::buffer(std::string()), zmq::send_flags::sndmore);
      zap.send(zmq::buffer(std::string()), zmq::send_flags::none);
    }
  }
};

RobotServer::RobotServer(RobotInterface& robot, const ServerParams& p) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.robot = &robot;
  m.p = p;
  const bool curve = !p.secret_key_file.empty();
  if (!is_loopback(p.bind) && !curve)
    throw ConfigError("server.bind " + p.bind + ": not loopback, refusing to serve without CURVE keys");
  if (p.require_auth && !curve) throw ConfigError("server.require_auth: true needs server.secret_key_file");
  if (curve) {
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
  m.socket = zmq::socket_t(m.ctx, zmq::socket_type::rep);
  m.socket.set(zmq::sockopt::linger, 0);
  m.socket.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(kHeaderBytes + kMaxPayloadBytes));
  if (curve) {
    const std::string secret = read_key_file(p.secret_key_file);
    m.socket.set(zmq::sockopt::curve_server, 1);
    zmq_setsockopt(m.socket.handle(), ZMQ_CURVE_SECRETKEY, secret.c_str(), 41);
    m.socket.set(zmq::sockopt::zap_domain, "humanpt");
  }
  try {
    m.socket.bind(p.bind);
  } catch (const zmq::error_t& e) {
    m.zap_stop = true;
    if (m.zap_thread.joinable()) m.zap_thread.join();
    throw InputError("robot-server: cannot bind " + p.bind + ": " + e.what());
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
  return {m.requests, m.commands, m.clamped, m.bad, m.watchdog_stops, m.refused};
}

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
        if (!m.moving && m.watchdog_stops > 0) std::cerr << "robot-server: command received, robot moving again\n";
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

void RobotServer::watchdog() {
  Impl& m = *impl_;
  if (!m.moving) return;
  const double period_s = m.robot->period_s();
  const double idle_s = std::chrono::duration<double>(Clock::now() - m.last_command).count();
  if (idle_s < m.p.watchdog_cycles * period_s) return;
  m.robot->stop();
  m.moving = false;
  ++m.watchdog_stops;
  std::cerr << "robot-server: watchdog: no command for " << m.p.watchdog_cycles << " cycles (" << idle_s * 1000
            << " ms) on " << m.endpoint << "; robot stopped until a client commands again\n";
}

void RobotServer::run(const std::atomic<bool>& stop) {
  Impl& m = *impl_;
  const auto poll_ms = std::chrono::milliseconds(std::max(1L, std::lround(m.robot->period_s() * 1000)));
  while (!stop) {
    zmq::pollitem_t item{m.socket.handle(), 0, ZMQ_POLLIN, 0};
    try {
      zmq::poll(&item, 1, poll_ms);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;
      throw;
    }
    if (item.revents & ZMQ_POLLIN) {
      zmq::message_t msg;
      if (!m.socket.recv(msg, zmq::recv_flags::dontwait)) continue;
      while (msg.more()) {  // a multipart request is not ours; drain it and answer once
        zmq::message_t extra;
        (void)m.socket.recv(extra);
      }
      const auto d = decode_request(msg.data<std::uint8_t>(), msg.size());
      Reply r;
      if (d.value) {
        r = handle(*d.value);
      } else {
        ++m.bad;
        r.type = MsgType::Stop;  // the reply without a body; seq 0 marks "not your request"
        r.status = RobotStatus::Fault;
        r.error = "robot-server " + m.endpoint + ": refused request: " + d.message;
      }
      const auto bytes = encode(r);
      (void)m.socket.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
    }
    watchdog();
  }
  if (m.moving) m.robot->stop();
}

}  // namespace humanpt::remote
