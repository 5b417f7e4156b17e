#pragma once
// The cell as one session: the only owner of the control cycle. It owns the four components and the
// servo task, and drives the lifecycle
//     record file opened -> robot started (stop guard armed) -> cycles -> robot stopped -> report
// Each cycle: robot state -> camera view -> detect -> pose -> supervisor (servo) -> client hook ->
// one robot command; every N cycles a state vector is written to states.csv as it comes.
//
// Inside the loop nothing escapes: every plugin call is caught; a plugin exception, a robot fault, a
// non-finite output, a stalled call, too many image-source errors, a failed write of the recording
// or a signal (SIGINT, SIGTERM, SIGHUP) ends the run with a recorded reason, and the robot is stopped
// exactly once on every path (RobotStopGuard). docs/faults.md lists each fault and what follows.
#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/plugin_loader.hpp>
#include <humanpt/report/recording.hpp>
#include <humanpt/robot_link.hpp>
#include <humanpt/servo.hpp>
#include <humanpt/session/params.hpp>
#include <humanpt/supervisor.hpp>
#include <humanpt/tob_layout.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace humanpt {

class Config;
class PathFollower;
class LiveControls;
class SnapshotSlot;

/// Why a run ended.
enum class EndReason {
  Completed,        ///< the simulated operator finished (plus run.settle_s), or the path was followed
  SampleLimit,      ///< run.samples state vectors recorded
  EndOfStream,      ///< the image source has no more frames
  MaxDuration,      ///< run.max_duration_s reached (a safety stop)
  ClientStopped,    ///< the client's hook ended it (e.g. calibrate-tip has its poses)
  StopRequested,    ///< request_stop() (the operator's stop button)
  Signal,           ///< SIGINT, SIGTERM or SIGHUP
  SourceErrors,     ///< run.max_source_errors image-source errors in a row
  PluginException,  ///< a plugin call threw
  InvalidOutput,    ///< a plugin returned a non-finite pose, point or robot state
  Stall,            ///< a plugin call took longer than run.max_call_s
  RobotFault,       ///< the robot reported Fault (start, read or command)
  RecordingFailed,  ///< a recorded row could not be written (disk full, ...)
  StartFailed,      ///< the robot could not be started or placed: nothing moved
  Refused,          ///< refused for safety before anything moved (replay: path not reachable, not at its start)
};
/// "completed", "sample_limit", ... (the metrics' end_reason).
const char* to_string(EndReason r);
/// The run could not finish as asked because something failed (not the operator's choice).
bool is_fault(EndReason r);
/// Process exit code for a run that ended this way: 0 done, 128 + signal number when interrupted,
/// 2 when it could not start, 3 when it could not finish (a fault), 4 when refused for safety.
int exit_code(EndReason r, int signal_number);

/// What one control cycle saw, for a client of the session (tip calibration, window, tests).
struct CycleView {
  double t_s = 0;
  std::uint64_t cycle = 0;
  Pose wTf, wTc;
  const Detection& detection;
  const PoseResult& pose;
  Tracking tracking = Tracking::Lost;
  SceneTruth truth;  ///< valid only in a simulated scene
};

/// The components of a session, each with the name it was chosen by ("plugin:component"), for messages.
/// A path-following session (replay) needs only the robot.
struct SessionParts {
  Owned<RobotInterface> robot;
  Owned<ImageSource> source;
  Owned<FeatureDetector> detector;
  Owned<PoseEstimator> estimator;
  std::string robot_name = "robot", source_name = "image source", detector_name = "detector",
              estimator_name = "pose estimator";
  /// All four from the config's `plugins` section. @throws ConfigError / PluginError / InputError.
  static SessionParts teach(const Config& config);
  /// The robot only. @throws like teach().
  static SessionParts robot_only(const Config& config);
};

struct SessionOptions {
  std::string out_dir;          ///< where states.csv, metrics.json, summary.json and plots go ("": run.out or results/<experiment>)
  std::string record_name = "states.csv";
  bool handle_signals = true;   ///< install a SignalScope for the run
  bool write_figures = true;
  /// Called after every cycle's measurement; returning false ends the run (EndReason::ClientStopped).
  std::function<bool(const CycleView&)> on_cycle;
  /// Called every progress_every cycles (a progress line for a terminal).
  std::function<void(const struct SessionProgress&)> on_progress;
  int progress_every = 100;
  /// The operator's window (may be null): controls the teach loop reads once per cycle
  /// (live_controls.hpp), and the slot it publishes the latest cycle to (live_view.hpp).
  std::shared_ptr<LiveControls> live;
  std::shared_ptr<SnapshotSlot> view;
  /// With a simulated robot, each cycle takes the robot's period of wall time (a window's operator
  /// watches it at the real pace); otherwise the simulation runs as fast as it can.
  bool pace_real_time = false;
};

struct SessionProgress {
  double t_s = 0;
  std::uint64_t cycle = 0, samples = 0, lost_cycles = 0;
  double servo_error_mm = 0, servo_error_deg = 0;
  double duration_s = 0;  ///< of the path being followed (replay), else 0
  double tip_error_mm = 0;  ///< replay: tool tip to path
};

/// How a replay follows its path.
struct FollowOptions {
  bool dry_run = true;  ///< check reachability with the robot's ArmKinematics before anything moves
  calibration::ReachLimits reach;
  double start_tolerance_mm = 5, start_tolerance_deg = 2;  ///< a real robot must already be at the start
  std::string metadata;  ///< the comment line of the recording
};

/// The speed limits a replay's commands are checked against (the paper's controller), per cycle.
constexpr double kMaxFollowLinear_mm_s = 100, kMaxFollowAngular_deg_s = 60;

/// What a run did, for the report and the tests.
struct SessionSummary {
  std::string experiment;
  EndReason end = EndReason::Completed;
  std::string end_detail;       ///< what failed, with the component and the reason
  int signal_number = 0;
  int exit_code = 0;
  std::uint64_t cycles = 0, samples = 0;
  SupervisorCounts tracking;
  std::uint64_t source_errors = 0, robot_warnings = 0;
  std::string last_robot_warning, last_source_error;
  double max_cmd_linear_mm_s = 0, max_cmd_angular_deg_s = 0;        ///< commanded
  double max_flange_linear_mm_s = 0, max_flange_angular_deg_s = 0;  ///< measured from ^W T_F
  std::uint64_t limit_violations = 0;                               ///< cycles over a limit (must be 0)
  std::uint64_t joint_limit_cycles = 0, singular_cycles = 0, speed_clamped_cycles = 0;
  double simulated_s = 0, wall_s = 0, cpu_s = 0;
  /// Wall time per phase over the run, s.
  double time_image_s = 0, time_detect_s = 0, time_pose_s = 0, time_servo_s = 0, time_robot_s = 0, time_record_s = 0;
  double final_error_mm = 0, final_error_deg = 0;
  std::vector<double> error_mm_per_cycle;  ///< servo error |D - G| each cycle (NaN when not tracking)
  report::RunScore score;
  bool robot_stopped = false;   ///< stop() was called (exactly once)
  std::string stop_error;       ///< what stop() reported, if anything
  /// The robot's link as the run left it (after stop()), when the robot has one (RobotLink): the
  /// serial line's or the socket's counters; summary.json `robot_link`.
  std::optional<RobotLinkState> link;
  std::string csv_path, metrics_path, summary_path;
  std::vector<std::string> plots;
  std::vector<std::string> write_errors;  ///< outputs that could not be written, with the reason

  bool interrupted() const { return end == EndReason::Signal || end == EndReason::StopRequested; }
};

class Session {
 public:
  /// Reads run, cell, servo and tob from the config. @throws ConfigError.
  Session(const Config& config, SessionParts parts, SessionOptions options = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// The teach loop: servo on the TOB, state vectors recorded. Throws only before the robot is started
  /// (InputError when the record file cannot be created, RunError when the simulated arm cannot be
  /// placed); afterwards every failure ends the run with a reason and the robot stopped.
  SessionSummary run();
  /// The replay loop: the tool tip follows `follower`; every cycle's tip and path target are recorded.
  /// The robot must be at the path's start (a simulated arm is placed there). Throws like run().
  SessionSummary follow(const PathFollower& follower, const FollowOptions& options = {});

  /// Ends the running loop at the next cycle, or before this cycle's command if it is under way: no
  /// further command is sent (thread-safe; the operator's stop button). The robot is then stopped.
  void request_stop() { stop_requested_ = true; }

  RobotInterface& robot() { return *parts_.robot; }
  PoseServo* servo() { return servo_.get(); }
  TrackingSupervisor* supervisor() { return supervisor_.get(); }
  const RunParams& run_params() const { return run_; }
  const CellParams& cell() const { return cell_; }
  const TobLayout& layout() const { return layout_; }
  const std::string& out_dir() const { return out_dir_; }

 private:
  struct Loop;
  SessionSummary finish(Loop& loop);
  bool stop_now() const;

  std::string config_file_;
  SessionParts parts_;
  SessionOptions options_;
  RunParams run_;
  CellParams cell_;
  ServoParams servo_params_;
  TobLayout layout_;
  std::unique_ptr<PoseServo> servo_;
  std::unique_ptr<TrackingSupervisor> supervisor_;
  std::string out_dir_;
  std::atomic<bool> stop_requested_{false};
};

/// Loads a config file, creates its four components and runs the teach loop.
/// @throws ConfigError / PluginError / InputError before the robot is started (see Session::run).
SessionSummary run_config(const std::string& config_file, SessionOptions options = {});

}  // namespace humanpt
