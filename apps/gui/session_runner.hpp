#pragma once
// The window's handle on one teach session (core/session): loads the config's components, runs the
// loop in its own thread, and hands the window the live controls and the latest-snapshot slot. The loop
// never waits for the window; the window never touches the session's objects while the loop runs.
#include <humanpt/config.hpp>
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/live_view.hpp>
#include <humanpt/session/path_follower.hpp>
#include <humanpt/session/session.hpp>

#include <functional>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>

namespace humanpt::gui {

class SessionRunner {
 public:
  /// Reads the config (not yet the plugins). @throws ConfigError naming the file and key.
  SessionRunner(const std::string& config_file, std::string out_dir);
  ~SessionRunner();  ///< stops a running loop and waits for it (the robot is stopped)
  SessionRunner(const SessionRunner&) = delete;
  SessionRunner& operator=(const SessionRunner&) = delete;

  /// Loads the four components and starts the loop in a thread (servo as the controls say: paused or
  /// not). @throws ConfigError / PluginError / InputError when a component or the output cannot be made.
  void start();
  /// The replay: the robot of `replay_config` (its `plugins.robot`, `robot`, `replay` sections) follows
  /// `path_csv` at `speed_mm_s` (<= 100), after the session's own dry run; pausable with the servo
  /// pause. Output (replay.csv, summary.json, ...) into <out>/replay. @throws like start().
  void start_replay(const std::string& replay_config, const std::string& path_csv, double speed_mm_s);
  /// A teach loop with a client's per-cycle hook (the tip calibration: `on_cycle` returning false ends
  /// the run, EndReason::ClientStopped), its output (states.csv, summary.json, ...) into `out_dir`,
  /// without the trajectory figures. `on_cycle` runs in the loop's thread. @throws like start().
  void start_client(std::function<bool(const CycleView&)> on_cycle, const std::string& out_dir);
  /// The reachability check alone, without moving: the replay robot's kinematics along the path (joint
  /// seed 0). @return "" when reachable, else the failure ("sample N (...): reason") and its index in
  /// `index`. @throws ConfigError / PluginError / InputError, or std::runtime_error when the robot
  /// offers no kinematics.
  std::string dry_run(const std::string& replay_config, const std::string& path_csv, std::size_t& index);
  /// The operator's stop: no further command is sent, the robot is stopped (within one cycle).
  void stop();
  /// Waits for the loop's thread (after stop() or the run's own end).
  void join();
  bool replaying() const { return replaying_; }
  bool running() const { return thread_.joinable() && !finished_.load(); }
  bool finished() const { return finished_.load(); }
  /// The summary of the last run, once finished (joined).
  const std::optional<SessionSummary>& summary() const { return summary_; }
  /// What went wrong starting or running, if anything ("" none).
  const std::string& error() const { return error_; }

  LiveControls& controls() { return *controls_; }
  SnapshotSlot& view() { return *view_; }
  const Config& config() const { return config_; }
  const std::string& out_dir() const { return out_dir_; }
  /// The settings the config starts with (for the window's widgets before a run).
  const ServoParams& servo_params() const { return servo_; }
  const RunParams& run_params() const { return run_; }
  std::optional<SegmentationSettings> initial_segmentation() const { return seg0_; }
  /// Real-time pacing of a simulated robot (the default, for an operator); tests may run unpaced.
  void set_pace_real_time(bool on) { pace_ = on; }
  /// The states.csv of the last run ("" none yet).
  std::string record_path() const;
  /// Asked before start(), start_replay() and dry_run(): "" when the cell is free, else what holds it
  /// (a calibration command the window runs); those then throw std::runtime_error saying so.
  void set_cell_guard(std::function<std::string()> guard) { cell_guard_ = std::move(guard); }

 private:
  Config config_;
  std::string out_dir_;
  ServoParams servo_;
  RunParams run_;
  std::optional<SegmentationSettings> seg0_;
  std::shared_ptr<LiveControls> controls_ = std::make_shared<LiveControls>();
  std::shared_ptr<SnapshotSlot> view_ = std::make_shared<SnapshotSlot>();
  std::unique_ptr<Session> session_;
  std::thread thread_;
  std::atomic<bool> finished_{false};
  bool pace_ = true;
  bool replaying_ = false;
  std::unique_ptr<PathFollower> follower_;
  void launch_prepare(SessionOptions& so);
  void launch(std::function<SessionSummary(Session&)> body);
  std::optional<SessionSummary> summary_;
  std::string error_;
  std::function<std::string()> cell_guard_;
  void check_cell_free() const;
};

}  // namespace humanpt::gui
