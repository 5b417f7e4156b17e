#pragma once
// Acquisition at calibration stations: the robot is moved to each station through the RobotInterface
// (one flange twist per control period, never faster than the configured limits, which the robot clamps
// to its own too), holds still for settle_s, and at each station the complex image is captured together
// with the flange pose measured at that moment; the detector and the pose estimator run on it.
//
// Safety, as in the session (core/session): the robot is stopped exactly once on every exit path
// (RobotStopGuard armed before start()); every plugin call is caught; a fault, a throw, a stalled call,
// a non-finite state, a signal (SIGINT, SIGTERM, SIGHUP) or the stop flag ends the acquisition with a
// reason (EndReason) and what was captured so far. A non-finite station pose is refused before anything
// moves; a robot offering ArmKinematics has every station checked for reach before anything moves.
//
// Frames: W world (robot base), F flange, C camera (PSVS), G TOB. Lengths mm, angles deg unless _rad.
#include <humanpt/features.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/session/session.hpp>

#include <atomic>
#include <optional>
#include <functional>
#include <string>
#include <vector>

namespace humanpt {
class ConfigNode;
}

namespace humanpt::cellcal {

struct AcquisitionOptions {
  double max_linear_mm_s = 100;   ///< commanded flange speed cap (the paper's controller: 100 mm/s)
  double max_angular_deg_s = 60;  ///< and 60 deg/s
  double gain_per_s = 1.5;        ///< proportional approach: twist = gain x remaining error, capped
  double arrive_mm = 0.2;         ///< a station is reached within this distance ...
  double arrive_deg = 0.02;       ///< ... and this angle of its flange pose
  double settle_s = 0.3;          ///< held still (zero twist) after arriving, before the capture
  double max_move_s = 60;         ///< a move that takes longer is given up (the station is marked, not captured)
  int frames = 1;                 ///< complex images captured per station (one period apart, arm still)
  double max_call_s = 2.0;        ///< a plugin call that takes longer ends the acquisition (a stalled device)
  bool handle_signals = true;     ///< install a SignalScope while moving
  bool place_simulated_start = true;  ///< a simulated arm is put at the first station (as an operator would)
  /// Simulator only: the camera mount the simulated scene is told (^F T_C as built, the truth the calibration
  /// must find). Unset: the nominal ^F T_C passed to acquire().
  std::optional<Pose> scene_fTc;
  const std::atomic<bool>* stop_flag = nullptr;  ///< set from another thread: ends at the next period

  /// Reads the keys max_linear_mm_s, max_angular_deg_s, gain_per_s, arrive_mm, arrive_deg, settle_s,
  /// max_move_s, frames of `cell_calibration` (other keys of that section are left to their readers).
  /// @throws ConfigError naming the key.
  static AcquisitionOptions from_config(const ConfigNode& section);
};

/// What one station gave.
struct StationCapture {
  int index = 0;                     ///< in the station list
  Pose wTf_goal = Pose::Identity();  ///< ^W T_F asked for
  Pose wTf = Pose::Identity();       ///< ^W T_F measured at the capture (the robot's own report)
  bool reached = false;              ///< arrived within arrive_mm / arrive_deg
  bool captured = false;             ///< at least one frame was grabbed
  double reach_error_mm = 0, reach_error_deg = 0;  ///< measured pose to goal, at the capture
  std::vector<Frame> frames;         ///< the complex images (AcquisitionOptions::frames of them)
  std::vector<Detection> detections; ///< the detector's output per frame
  std::vector<PoseResult> poses;     ///< the pose estimator's ^C T_G per frame
  std::vector<SceneTruth> truths;    ///< simulator truth per frame (invalid for a real camera)
  std::string problem;               ///< why the station is unusable ("" when every frame has three sources)

  /// Every frame has its three sources paired and a pose.
  bool complete() const;
};

/// Everything acquired, and how it ended.
struct AcquisitionResult {
  std::vector<StationCapture> captures;  ///< one per station visited (all, when completed)
  EndReason end = EndReason::Completed;
  std::string end_detail;
  int signal_number = 0;
  bool robot_stopped = false;  ///< stop() was called (exactly once)
  std::string stop_error;
  double max_cmd_linear_mm_s = 0, max_cmd_angular_deg_s = 0;        ///< commanded
  double max_flange_linear_mm_s = 0, max_flange_angular_deg_s = 0;  ///< measured from ^W T_F per period
  std::uint64_t periods = 0;
  double robot_time_s = 0;  ///< periods x period_s

  bool completed() const { return end == EndReason::Completed; }
  /// Process exit code as a session's (session.hpp: exit_code).
  int exit_code() const { return humanpt::exit_code(end, signal_number); }
  /// Captures with complete detections.
  int complete_count() const;
};

/// Moves the robot of `parts` through `wTf_stations` (in order) and captures at each. parts.robot is
/// needed; parts.source, parts.detector and parts.estimator too (else std::logic_error).
/// @param fTc the nominal ^F T_C (where the camera is believed to be; told to a simulated scene unless
///        options.scene_fTc is set).
/// @param on_station called after each station (progress lines); a throw from it ends the acquisition.
/// Never throws once the robot is started: every failure is an EndReason with the robot stopped.
/// @throws std::logic_error for missing parts, std::invalid_argument for invalid options.
AcquisitionResult acquire(SessionParts& parts, const std::vector<Pose>& wTf_stations, const Pose& fTc,
                          const AcquisitionOptions& options,
                          const std::function<void(const StationCapture&)>& on_station = {});

}  // namespace humanpt::cellcal
