// A tip pivoting on a fixed point P': the truth that the live tip calibration's tests and its benchmark
// (bench/tip_hook.cpp) feed it. The TOB's tip at ^G P = kTip_mm, P' at kPivot_mm in W.
#pragma once
#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/geometry.hpp>

namespace humanpt::calibration::pivot_scene {

inline const Vec3 kTip_mm(3, -4, 60), kPivot_mm(150, 1378, 448);

/// ^W T_G with the tip on P' at a tilt (ax, ay) about the middle orientation.
inline Pose tilted(double ax_deg, double ay_deg) {
  Pose T = Pose::Identity();
  T.linear() = rot_z(deg2rad(-90)) * rot_x(deg2rad(ax_deg)) * rot_y(deg2rad(ay_deg));
  T.translation() = kPivot_mm - T.linear() * kTip_mm;
  return T;
}

/// The mark on P' alone (one pair of sources), seen from a camera at `wTf` ^F T_C.
inline TipObservation mark(const Pose& wTf, const Pose& fTc) {
  TipObservation o;
  o.pairs = 1;
  o.wTf = wTf;
  o.wTc = wTf * fTc;
  o.first_pair_cP_mm = o.wTc.inverse() * kPivot_mm;
  return o;
}

}  // namespace humanpt::calibration::pivot_scene
