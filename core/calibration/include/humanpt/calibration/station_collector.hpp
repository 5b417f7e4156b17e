#pragma once
// Live tip calibration: picks the calibration poses out of a stream of measured TOB poses. The
// operator holds the tip on a point and tilts the TOB, pausing at each tilt; a pose is taken as
// the mean of one pause (a run of measurements that stay within a small spread of their mean),
// and only if its orientation differs enough from every pose taken so far (a pause close to an
// earlier pose replaces it when it lasted longer).
#include <humanpt/geometry.hpp>

#include <Eigen/Geometry>
#include <vector>

namespace humanpt::calibration {

struct StationLimits {
  int min_cycles = 10;              ///< measurements a pause must last to count
  double steady_deg = 0.5;          ///< a measurement farther than this from the pause's mean ends it
  double steady_mm = 1.0;
  double min_separation_deg = 1.5;  ///< from every pose already taken
};

class StationCollector {
 public:
  explicit StationCollector(const StationLimits& limits = {}) : limits_(limits) {}
  /// One measured ^W T_G. Returns true when it ended a pause that became a new station.
  bool add(const Pose& wTg);
  /// No measurement this cycle (TOB lost or partial): ends the current pause. True on a new station.
  bool interrupt();
  const std::vector<Pose>& stations() const { return stations_; }
  /// Measurements averaged into each station.
  const std::vector<int>& station_cycles() const { return cycles_; }
  /// Pauses long enough but too close to an earlier station (merged into it) — for the operator.
  int rejected_repeats() const { return repeats_; }

 private:
  bool finish_run();
  StationLimits limits_;
  PoseMean run_;  // the current pause
  int repeats_ = 0;
  std::vector<Pose> stations_;
  std::vector<int> cycles_;
};

}  // namespace humanpt::calibration
