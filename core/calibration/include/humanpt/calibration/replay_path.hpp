#pragma once
// Replay of a taught tip path: the arc-length geometry, a trapezoidal speed profile on it, and the
// reachability dry run. Frames: W world, B robot base, F flange, T the torch tip (TCP). mm, deg, s.
#include <humanpt/calibration/path_file.hpp>
#include <humanpt/interfaces.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::calibration {

/// Absolute cap of the replay speed (the paper's low-level limit), mm/s.
constexpr double kMaxReplaySpeed_mm_s = 100;
/// Rotation is counted in the arc length as this many mm per rad (100 mm/s against 60 deg/s), so that
/// a turn on the spot still takes time.
constexpr double kRotationLength_mm_per_rad = 100.0 / deg2rad(60.0);

/// The path as a curve of arc length s: positions interpolated linearly, rotations by slerp.
class PathGeometry {
 public:
  /// @throws std::invalid_argument for fewer than 2 samples.
  explicit PathGeometry(const std::vector<PathSample>& samples);
  double length_mm() const { return cum_mm_.back(); }
  std::size_t size() const { return poses_.size(); }
  const Pose& sample(std::size_t i) const { return poses_[i]; }
  double s_of(std::size_t i) const { return cum_mm_[i]; }  ///< arc length at sample i, mm
  /// ^W T_T at arc length s (clamped to [0, length]).
  Pose at(double s_mm) const;
  /// Arc lengths of the corners: samples where the position path turns by more than min_turn_deg,
  /// the directions taken over chords of at least chord_mm either side (so that noise between close
  /// samples is no corner); of neighbouring candidates within chord_mm, the sharpest.
  std::vector<double> corners(double min_turn_deg, double chord_mm = 2.0) const;

 private:
  std::vector<Pose> poses_;
  std::vector<double> cum_mm_;
};

/// Trapezoidal speed profile over a length: accelerate at a, cruise at v, decelerate (a triangle when
/// the length is short).
class TrapezoidProfile {
 public:
  /// speed is capped at kMaxReplaySpeed_mm_s. @throws std::invalid_argument unless speed, accel > 0.
  TrapezoidProfile(double length_mm, double speed_mm_s, double accel_mm_s2);
  double duration_s() const { return duration_s_; }
  double speed_mm_s() const { return v_; }
  double s_at(double t_s) const;   ///< arc length at time t, mm
  double v_at(double t_s) const;   ///< speed at time t, mm/s

 private:
  double length_mm_, v_, a_, t_ramp_s_, duration_s_;
};

/// Trapezoidal profiles between stops (the path's corners): the speed is zero at every stop, so the
/// velocity vector's change, not only the speed's, stays within the acceleration limit at a corner.
class StopProfile {
 public:
  /// stops_mm: arc lengths strictly inside (0, length), ascending. @throws like TrapezoidProfile.
  StopProfile(double length_mm, const std::vector<double>& stops_mm, double speed_mm_s, double accel_mm_s2);
  double duration_s() const { return start_s_.back(); }
  double speed_mm_s() const;  ///< the highest cruise speed reached
  double s_at(double t_s) const;
  double v_at(double t_s) const;
  std::size_t stops() const { return pieces_.size() - 1; }

 private:
  std::vector<TrapezoidProfile> pieces_;
  std::vector<double> from_mm_, start_s_;  // piece i starts at from_mm_[i], time start_s_[i]; last = end
};

/// The first sample that fails the dry run, or none.
struct ReachFailure {
  std::size_t index = 0;
  StateVector X_WT;
  std::string reason;
};
struct ReachLimits {
  double joint_margin_deg = 5;
  double min_manipulability = 0.01;   ///< of ArmKinematics::manipulability (the PUMA's: m^3)
  double step_mm = 10;                ///< also check interpolated poses this far apart between samples
};

/// Checks every path sample in order, and the interpolated poses every step_mm before it (a failure
/// there names the sample the segment leads to, with "between samples i-1 and i"): the arm's inverse
/// kinematics of ^W T_F = ^W T_T (^F T_T)^-1 seeded with the previous solution (the first with `seed`),
/// joint limits with a margin, manipulability. On success `joints` holds one solution per sample.
/// The arm comes from the robot plugin (RobotInterface::arm_kinematics()).
std::optional<ReachFailure> dry_run(const PathGeometry& path, const Pose& fTt, const ArmKinematics& arm,
                                    const ArmKinematics::JointVector& seed, const ReachLimits& limits,
                                    std::vector<ArmKinematics::JointVector>* joints = nullptr);

/// Text of a failure: "sample 12 (x y z mm, yaw pitch roll deg): reason".
std::string describe(const ReachFailure& f);

}  // namespace humanpt::calibration
