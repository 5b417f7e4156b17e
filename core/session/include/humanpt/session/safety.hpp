#pragma once
// The two pieces that make "every exit path leaves the robot stopped, once" hold: a stop guard owned by
// the loop, and signals turned into a flag the loop reads each cycle.
#include <humanpt/interfaces.hpp>

#include <string>

namespace humanpt {

/// Stops the robot exactly once: explicitly with stop(), or on destruction (an exception, an early
/// return). Whatever RobotInterface::stop() throws is caught and kept.
class RobotStopGuard {
 public:
  explicit RobotStopGuard(RobotInterface& robot) : robot_(&robot) {}
  ~RobotStopGuard() { stop(); }
  RobotStopGuard(const RobotStopGuard&) = delete;
  RobotStopGuard& operator=(const RobotStopGuard&) = delete;

  /// robot.stop() the first time; later calls do nothing. @return "" or what stop() threw.
  const std::string& stop();
  bool stopped() const { return stopped_; }
  const std::string& error() const { return error_; }

 private:
  RobotInterface* robot_;
  bool stopped_ = false;
  std::string error_;
};

/// While a SignalScope lives, SIGINT, SIGTERM and SIGHUP only set a flag that the loop reads once per
/// cycle; the previous handlers come back when it is destroyed. A second such signal while the first
/// is pending ends the process with the default action at once (for a loop stuck in a call that never
/// returns: the robot's own watchdog, ALTER's or the robot server's, then holds the arm).
class SignalScope {
 public:
  SignalScope();
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

  /// The signal received since the scope began (0: none).
  static int received();
  /// "SIGINT", "SIGTERM", "SIGHUP" or "signal N".
  static std::string name(int signal_number);
};

}  // namespace humanpt
