#pragma once
// What a teach cycle shows the live tip calibration (calibrate-tip and the window's tip page).
#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/session/session.hpp>

namespace humanpt {

/// The cycle as the tip calibration reads it: ^W T_G = ^W T_C ^C T_G when the TOB pose was found, the
/// first pair's ^C t (the mark on P' when it is alone), and the simulator's tip ^G t_P and P' when the
/// scene gives its truth.
inline calibration::TipObservation tip_observation(const CycleView& v) {
  calibration::TipObservation o;
  o.t_s = v.t_s;
  o.tob_seen = v.pose.ok;
  if (v.pose.ok) o.wTg = v.wTc * v.pose.cTg;
  o.pairs = v.detection.pairs.size();
  if (!v.detection.pairs.empty()) o.first_pair_cP_mm = v.detection.pairs[0].point_mm;
  o.wTf = v.wTf;
  o.wTc = v.wTc;
  if (v.truth.valid) {
    o.true_gTp_mm = (v.truth.wTg.inverse() * v.truth.wTp).translation();
    o.true_wPprime_mm = v.truth.wTp.translation();
  }
  return o;
}

}  // namespace humanpt
