#pragma once
// The closed servo loop behind `humanpt run`, usable from tests without a process.
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/report/error_stats.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace humanpt::cli {

/// What one control cycle saw, for a command built on the loop (e.g. live tip calibration).
struct CycleView {
  double t_s = 0;
  std::uint64_t cycle = 0;
  Pose wTf, wTc;
  const Detection& detection;
  const PoseResult& pose;
  SceneTruth truth;  ///< valid only in a simulated scene
};

struct RunOptions {
  std::string config;
  std::string out_dir;
  bool quiet = false;
  /// Called after every cycle's measurement; returning false ends the run there (robot stopped).
  std::function<bool(const CycleView&)> on_cycle;
};

/// What a run measured, for the report and for the integration tests.
struct RunSummary {
  std::string experiment;
  std::uint64_t cycles = 0, samples = 0;
  std::uint64_t lost_cycles = 0, partial_cycles = 0, lost_events = 0, returning_cycles = 0;
  double max_cmd_linear_mm_s = 0, max_cmd_angular_deg_s = 0;          ///< commanded (servo output)
  double max_flange_linear_mm_s = 0, max_flange_angular_deg_s = 0;    ///< measured from ^W T_F
  std::uint64_t limit_violations = 0;                                 ///< cycles over a limit (must be 0)
  std::uint64_t joint_limit_cycles = 0, singular_cycles = 0;          ///< robot warnings
  double simulated_s = 0, wall_s = 0;
  double cpu_s = 0;  ///< this process's CPU time over the loop: what the run costs, whatever else the machine runs
  /// Wall time per phase over the run (the simulator's per-cycle split), s.
  double time_image_s = 0, time_detect_s = 0, time_pose_s = 0, time_servo_s = 0, time_robot_s = 0, time_record_s = 0;
  double final_error_mm = 0, final_error_deg = 0;
  std::vector<double> error_mm_per_cycle;   ///< servo error |D - G| each cycle
  report::ErrorTable table;                 ///< recorded vs truth
  bool has_table = false;
  std::optional<report::ErrorTable> table_about_mean;  ///< static: spread about the sample mean
  std::optional<report::DistanceSummary> path_deviation;  ///< from the ideal path (circle, trapezium)
  std::string csv_path, metrics_path;
  std::vector<std::string> plots;
  bool interrupted = false;
};

/// Runs the experiment a config describes. @throws ConfigError / PluginError / InputError at start-up.
RunSummary run_loop(const RunOptions& options);
/// run_loop + the printed report; returns the process exit code.
int run_experiment(const RunOptions& options);

}  // namespace humanpt::cli
