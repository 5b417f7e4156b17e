#pragma once
// Helpers of the remote tests: a robot that records what reaches it, and a server run on a thread.
// Only the plugin's public API (tests/test_remote_closed_loop.cpp uses it too); the client's helpers,
// which need the private remote_robot.hpp, are in test_remote_client.hpp.
#include <humanpt/remote/robot_server.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace humanpt::test {

/// Records every twist and stop; its pose integrates the twists (translation only), so that a test
/// can see whether the robot moved.
class MockRobot final : public RobotInterface, public SimulatedRobot {
 public:
  explicit MockRobot(double period_s = 0.01, bool simulated = false) : period_s_(period_s), simulated_(simulated) {}
  RobotStatus start() override { return RobotStatus::Ok; }
  RobotStatus read(RobotState& s) override {
    std::lock_guard<std::mutex> l(m_);
    s.wTf = wTf_;
    s.stamp_s = t_s_;
    return RobotStatus::Ok;
  }
  RobotStatus command(const FlangeTwist& fV) override {
    std::lock_guard<std::mutex> l(m_);
    last_ = fV, ++commands_, moving_ = fV.v_mm_s.norm() > 0;
    wTf_.translation() += fV.v_mm_s * period_s_;
    t_s_ += period_s_;
    return RobotStatus::Ok;
  }
  void stop() override {
    std::lock_guard<std::mutex> l(m_);
    ++stops_, moving_ = false;
    stop_time_ = std::chrono::steady_clock::now();
  }
  double period_s() const override { return period_s_; }
  std::string last_error() const override { return ""; }
  SimulatedRobot* simulated_robot() override { return simulated_ ? this : nullptr; }
  bool place_flange(const Pose& wTf) override {
    std::lock_guard<std::mutex> l(m_);
    wTf_ = wTf;
    return true;
  }
  FlangeTwist last() const { std::lock_guard<std::mutex> l(m_); return last_; }
  int commands() const { std::lock_guard<std::mutex> l(m_); return commands_; }
  int stops() const { std::lock_guard<std::mutex> l(m_); return stops_; }
  bool moving() const { std::lock_guard<std::mutex> l(m_); return moving_; }
  std::chrono::steady_clock::time_point stop_time() const { std::lock_guard<std::mutex> l(m_); return stop_time_; }

 private:
  mutable std::mutex m_;
  double period_s_;
  bool simulated_;
  Pose wTf_ = Pose::Identity();
  double t_s_ = 0;
  FlangeTwist last_;
  int commands_ = 0, stops_ = 0;
  bool moving_ = false;
  std::chrono::steady_clock::time_point stop_time_;
};

/// Collects log lines (thread-safe: the ZAP thread logs too).
class LogLines {
 public:
  remote::LogSink sink() {
    return [this](const std::string& line) {
      std::lock_guard<std::mutex> l(m_);
      lines_.push_back(line);
    };
  }
  std::vector<std::string> lines() const { std::lock_guard<std::mutex> l(m_); return lines_; }
  std::size_t count(const std::string& part) const {
    std::lock_guard<std::mutex> l(m_);
    std::size_t n = 0;
    for (const auto& s : lines_) n += s.find(part) != std::string::npos;
    return n;
  }

 private:
  mutable std::mutex m_;
  std::vector<std::string> lines_;
};

/// A RobotServer serving on its own thread until destroyed.
class ServerThread {
 public:
  ServerThread(RobotInterface& robot, const remote::ServerParams& p, remote::LogSink log = {})
      : server_(robot, p, std::move(log)) {
    thread_ = std::thread([this] { server_.run(stop_); });
  }
  ~ServerThread() {
    stop_ = true;
    thread_.join();
  }
  remote::RobotServer& server() { return server_; }
  std::string endpoint() const { return server_.endpoint(); }

 private:
  remote::RobotServer server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

inline remote::ServerParams loopback_params(int watchdog_cycles = 10) {
  remote::ServerParams p;
  p.bind = "tcp://127.0.0.1:*";  // the system picks a free port
  p.watchdog_cycles = watchdog_cycles;
  return p;
}

}  // namespace humanpt::test
