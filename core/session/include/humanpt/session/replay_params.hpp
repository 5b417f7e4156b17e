#pragma once
// The `replay` config section and the path follower it makes (shared by `humanpt replay` and the
// operator's window).
#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/session/path_follower.hpp>

#include <string>

namespace humanpt {

class Config;

/// The `replay` section.
struct ReplayParams {
  Pose fTt = Pose::Identity();   ///< tool_mm: the torch TCP ^F T_T [x, y, z, yaw, pitch, roll]
  double speed_mm_s = 15, accel_mm_s2 = 40;
  double gain_per_s = 5;         ///< K of the feedback on the flange pose error
  double corner_deg = 20;        ///< the torch stops where the path turns more sharply (180: never)
  calibration::ReachLimits reach;
  bool dry_run = true;           ///< check reachability with the robot's kinematics before moving
  std::string out_dir = "results/replay";

  /// @throws ConfigError naming the key and the expected range.
  static ReplayParams from_config(const Config& c);
};

/// The follower of a path CSV at the params' speed, stopping at corners sharper than corner_deg.
/// @throws InputError naming the file (read_path_csv), std::invalid_argument for a path too short.
PathFollower make_follower(const ReplayParams& p, const std::string& path_csv);

}  // namespace humanpt
