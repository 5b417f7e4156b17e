#pragma once
// The window's handle on one teach session (core/session): loads the config's components, runs the
// loop in its own thread, and hands the window the live controls and the latest-snapshot slot. The loop
// never waits for the window; the window never touches the session's objects while the loop runs.
#include <humanpt/config.hpp>
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/live_view.hpp>
#include <humanpt/session/session.hpp>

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
  /// The operator's stop: no further command is sent, the robot is stopped (within one cycle).
  void stop();
  /// Waits for the loop's thread (after stop() or the run's own end).
  void join();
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
  std::optional<SessionSummary> summary_;
  std::string error_;
};

}  // namespace humanpt::gui
