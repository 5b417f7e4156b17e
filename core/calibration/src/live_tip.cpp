#include <humanpt/calibration/live_tip.hpp>

#include <humanpt/config.hpp>

namespace humanpt::calibration {

TipCalibrationParams TipCalibrationParams::from_config(const Config& c) {
  TipCalibrationParams p;
  const ConfigNode s = c.section("calibration");
  if (!s.defined()) return p;
  s.check_keys({"poses", "method", "point_mm", "min_cycles", "steady_deg", "steady_mm", "min_separation_deg",
                "min_rotation_spread_deg", "max_condition_number", "out"});
  p.poses = s.get<int>("poses", p.poses);
  if (p.poses < 3) s.child("poses").fail("expected >= 3 (the pivot solve needs 3 poses)");
  const std::string method = s.get<std::string>("method", "pivot");
  if (method != "pivot" && method != "paper") s.child("method").fail("expected pivot or paper, got \"" + method + "\"");
  p.method = method == "paper" ? TipMethod::Paper : TipMethod::Pivot;
  if (s.has("point_mm")) p.point_mm = s.require<Vec3>("point_mm");
  p.stations.min_cycles = s.get<int>("min_cycles", p.stations.min_cycles);
  if (p.stations.min_cycles < 1) s.child("min_cycles").fail("expected >= 1 cycle");
  p.stations.steady_deg = s.get<double>("steady_deg", p.stations.steady_deg);
  if (!(p.stations.steady_deg > 0)) s.child("steady_deg").fail("expected > 0 deg");
  p.stations.steady_mm = s.get<double>("steady_mm", p.stations.steady_mm);
  if (!(p.stations.steady_mm > 0)) s.child("steady_mm").fail("expected > 0 mm");
  p.stations.min_separation_deg = s.get<double>("min_separation_deg", p.stations.min_separation_deg);
  if (p.stations.min_separation_deg < 0) s.child("min_separation_deg").fail("expected >= 0 deg");
  p.limits.min_rotation_spread_deg = s.get<double>("min_rotation_spread_deg", p.limits.min_rotation_spread_deg);
  p.limits.max_condition_number = s.get<double>("max_condition_number", p.limits.max_condition_number);
  if (s.has("out")) p.out_dir = c.resolve_path(s.require<std::string>("out"));
  return p;
}

const char* config_name(TipMethod m) {
  switch (m) {
    case TipMethod::Pivot: return "pivot";
    case TipMethod::Paper: return "paper";
    case TipMethod::Geometric: return "geometric";
  }
  return "?";
}

const char* to_string(TipPhase p) {
  switch (p) {
    case TipPhase::Waiting: return "waiting";
    case TipPhase::MeasuringPoint: return "measuring P'";
    case TipPhase::TobInView: return "TOB in view";
    case TipPhase::TobNotInView: return "TOB not in view";
  }
  return "?";
}

LiveTipCalibration::LiveTipCalibration(TipCalibrationParams params)
    : params_(std::move(params)), collector_(params_.stations) {}

bool LiveTipCalibration::add(const TipObservation& o) {
  t_s_ = o.t_s;
  in_view_ = o.tob_seen;
  bool new_pose = false;
  if (o.tob_seen) {
    seen_tob_ = true;
    new_pose = collector_.add(o.wTg);
    if (o.true_gTp_mm) true_tip_ = o.true_gTp_mm;
    if (o.true_wPprime_mm) true_point_ = o.true_wPprime_mm;
  } else {
    new_pose = collector_.interrupt();
    // One source alone before the TOB came into view: the mark on P'.
    if (!seen_tob_ && o.pairs == 1) {
      fTc_ = o.wTf.inverse() * o.wTc;
      marker_.push_back({o.wTf, Pose::Identity(), o.first_pair_cP_mm});
    }
  }
  // A pause close to an earlier pose may replace it (StationCollector): the estimates change then too.
  if (new_pose || collector_.rejected_repeats() != repeats_seen_) update_estimates();
  return new_pose;
}

bool LiveTipCalibration::finish() {
  const bool new_pose = collector_.interrupt();
  update_estimates();
  return new_pose;
}

TipPhase LiveTipCalibration::phase() const {
  if (seen_tob_) return in_view_ ? TipPhase::TobInView : TipPhase::TobNotInView;
  return marker_.empty() ? TipPhase::Waiting : TipPhase::MeasuringPoint;
}

std::optional<Vec3> LiveTipCalibration::point_mm() const {
  if (!marker_.empty()) return measure_point_eq10_11(marker_, fTc_);
  return params_.point_mm;
}

void LiveTipCalibration::update_estimates() {
  ++serial_;
  repeats_seen_ = collector_.rejected_repeats();
  const auto& st = poses();
  pivot_.reset();
  paper_.reset();
  if (st.size() >= 3) pivot_ = tip_pivot(st, params_.limits);
  const std::optional<Vec3> point = point_mm();
  if (point && !st.empty()) paper_ = tip_paper_eq12_13(st, *point);
}

const TipResult* LiveTipCalibration::chosen() const {
  const auto& r = params_.method == TipMethod::Paper ? paper_ : pivot_;
  return r ? &*r : nullptr;
}

TipProgress LiveTipCalibration::progress() const {
  TipProgress p;
  p.t_s = t_s_;
  p.serial = serial_;
  p.phase = phase();
  p.poses = poses().size();
  p.poses_wanted = params_.poses;
  p.rejected_repeats = rejected_repeats();
  p.point_samples = marker_.size();
  p.point_mm = point_mm();
  p.point_measured = point_measured();
  p.pivot = pivot_;
  p.paper = paper_;
  p.method = params_.method;
  p.true_gTp_mm = true_tip_;
  if (const TipResult* tip = chosen())
    for (const Pose& wTg : poses()) p.residual_mm.push_back((wTg * tip->gTp_mm - tip->wPivot_mm).norm());
  return p;
}

}  // namespace humanpt::calibration
