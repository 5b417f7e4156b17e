#pragma once
// The run-level config sections read by the session: `run` (what to record, when to stop) and `cell`
// (where the camera sits on the flange). Strict: an unknown key or a value out of range is a ConfigError
// naming the file, line and key.
#include <humanpt/geometry.hpp>

#include <string>

namespace humanpt {

class Config;

/// The `run` section.
struct RunParams {
  std::string experiment = "none";  ///< static | circle | trapezium | none (which paper table to compare)
  int record_every = 10;            ///< the paper's recording delay, cycles per state vector
  int samples = 0;                  ///< stop after this many state vectors (0: when the path ends)
  double max_duration_s = 600;      ///< safety stop, in the robot's time
  double settle_s = 1.0;            ///< keep running this long after a simulated operator stops
  StateVector initial_offset{};     ///< initial camera pose relative to the desired one (simulator only)
  bool average = true;              ///< record the mean of each window's measurements (else the last)
  int max_source_errors = 10;       ///< consecutive image-source errors that end the run
  double max_call_s = 2.0;          ///< a plugin call that takes longer ends the run (a stalled device)
  std::string out_dir;              ///< `out`, resolved against the config file ("" = results/<experiment>)

  /// @throws ConfigError naming the key and the expected range.
  static RunParams from_config(const Config& config);
};

/// The `cell` section.
struct CellParams {
  Pose fTc = Pose::Identity();  ///< `fTc`: ^F T_C, the camera on the flange (hand-eye), [x y z yaw pitch roll] mm/deg

  /// @throws ConfigError naming the key.
  static CellParams from_config(const Config& config);
};

}  // namespace humanpt
