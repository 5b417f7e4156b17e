#pragma once
// The replay's control law: the torch tip T follows a taught path on a speed profile. Per period the
// flange twist is the path's own flange motion over the period (feedforward) plus K times the flange
// pose error now (feedback), both in W, then expressed in F:
//   v_W = (p_F,path(t + dt) - p_F,path(t)) / dt + K (p_F,path(t) - p_F)
//   w_W = rotvec(R_F,path(t) -> R_F,path(t + dt)) / dt + K rotvec(R_F -> R_F,path(t))
// with ^W T_F,path = ^W T_T,path (^F T_T)^-1. Frames: W world, F flange, T tool tip. mm, rad, s.
#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/interfaces.hpp>

namespace humanpt {

class PathFollower {
 public:
  /// @param fTt the tool tip (TCP) on the flange. @param gain_per_s K of the feedback (>= 0).
  PathFollower(calibration::PathGeometry path, calibration::StopProfile profile, const Pose& fTt,
               double gain_per_s);

  double duration_s() const { return profile_.duration_s(); }
  const calibration::PathGeometry& path() const { return path_; }
  const calibration::StopProfile& profile() const { return profile_; }
  const Pose& fTt() const { return fTt_; }
  /// ^W T_T on the path at time t (the start before 0, the end after the profile).
  Pose tip_target(double t_s) const { return path_.at(profile_.s_at(t_s)); }
  /// ^W T_F that puts the tip on the path's start.
  Pose flange_start() const { return tip_target(0) * tTf_; }
  /// The flange twist (frame F) for the period [t, t + period] from the flange pose ^W T_F now.
  FlangeTwist command(double t_s, double period_s, const Pose& wTf) const;

 private:
  calibration::PathGeometry path_;
  calibration::StopProfile profile_;
  Pose fTt_, tTf_;
  double gain_per_s_;
};

}  // namespace humanpt
