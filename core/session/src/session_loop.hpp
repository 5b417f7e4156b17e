#pragma once
// The shared skeleton of the session's loops (private to core/session): guarded plugin calls, the
// robot's lifecycle and status handling, the recording as it comes, and the end of the run.
#include <humanpt/build_speed.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/report/recorder.hpp>
#include <humanpt/session/safety.hpp>
#include <humanpt/session/session.hpp>

#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <optional>
#include <string>

namespace humanpt {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// "%.3g" of a number, for messages.
std::string format_number(double v);

struct Session::Loop {
  enum class Mode { Teach, Follow };
  Loop(Session& session, Mode mode);

  Session& s;
  Mode mode;
  SessionSummary sum;
  std::unique_ptr<report::StateRecorder> recorder;
  std::vector<report::RecordRow> rows;
  std::optional<RobotStopGuard> guard;
  std::vector<Vec3> ideal_path;
  bool with_tip = false;
  bool ended = false;
  double period_s = 0;
  Clock::time_point wall0;
  std::clock_t cpu0;
  std::optional<Pose> prev_wTf;
  double flange_linear_mm_s = 0, flange_angular_deg_s = 0;  // measured over the last period
  double cmd_linear_mm_s = 0, cmd_angular_deg_s = 0;        // the last command sent
  std::uint32_t robot_flag_bits = 0;                        // of the last read
  std::string last_warning;

  /// Ends the run (the first reason wins).
  void end(EndReason r, std::string detail);
  /// Creates the output folder and the record file. @throws InputError naming the path.
  void open_record(const std::string& dir, const std::string& name, bool tip, const std::string& metadata,
                   const report::ColumnPrefixes& prefixes = {});

  /// The robot's link (ALTER's line, the server's socket) when the run has a window to copy it into;
  /// nullptr without a window, for a robot without a link, or when asking ended the run.
  const RobotLink* window_link();

  /// Runs one plugin call. An exception or a call longer than run.max_call_s ends the run.
  /// @return true when the call returned normally and in time.
  template <class F>
  bool call(const std::string& what, double& time_acc_s, F&& f) {
    const auto t0 = Clock::now();
    try {
      f();
    } catch (const std::exception& e) {
      time_acc_s += seconds_since(t0);
      end(EndReason::PluginException, what + " threw: " + e.what());
      return false;
    } catch (...) {
      time_acc_s += seconds_since(t0);
      end(EndReason::PluginException, what + " threw an unknown exception");
      return false;
    }
    const double dt = seconds_since(t0);
    time_acc_s += dt;
    if (dt > s.run_.max_call_s * kBuildSlowdown) {
      end(EndReason::Stall, what + " took " + format_number(dt) + " s (run.max_call_s = " +
                                format_number(s.run_.max_call_s) + " s)");
      return false;
    }
    return true;
  }

  /// Arms the stop guard and starts the robot; reads the first state. False when the run ended.
  bool start(RobotState& state);
  /// Reads the robot state; a Fault, a throw or a non-finite pose ends the run. Warnings are counted.
  bool read(RobotState& state);
  /// Checks and sends one command; a Fault or a throw ends the run.
  bool command(const FlangeTwist& fV, double max_linear_mm_s, double max_angular_rad_s);
  /// Signals, the stop button, the time and sample limits. False when the run ends here.
  bool prologue(double t_s, std::uint64_t cycle);
  /// The robot's flags into the cycle's flags and counters.
  void robot_flags(std::uint32_t flags, std::string& text);
  /// Writes a row to the record file as it comes; a failed write ends the run.
  bool record(const report::RecordRow& row);
  /// The client's hook; false (or a throw) ends the run.
  bool hook(const CycleView& view);
  void progress(double t_s, std::uint64_t cycle, double err_mm, double err_deg, double duration_s, double tip_mm);
  /// Replay: dry run, then the arm to the path's start.
  void prepare_follow(const PathFollower& follower, const FollowOptions& options, RobotState& state);
  /// The robot stopped (once), the record file closed.
  void stop_robot();
};

}  // namespace humanpt
