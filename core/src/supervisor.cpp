#include <humanpt/supervisor.hpp>

namespace humanpt {

const char* to_string(Tracking t) {
  switch (t) {
    case Tracking::Full: return "ok";
    case Tracking::Partial: return "partial";
    case Tracking::Lost: return "lost";
    case Tracking::Returning: return "lost|returning";
  }
  return "?";
}

TrackingSupervisor::TrackingSupervisor(PoseServo& servo, const std::array<Vec3, 3>& model_g)
    : servo_(servo), model_g_(model_g), on_loss_(servo.params().on_loss) {}

void TrackingSupervisor::reset() {
  last_cTg_.reset();
  partial_target_c_.reset();
  was_lost_ = false;
}

// G from the visible sources: each labelled source, moved back by its offset in G rotated with the
// last full pose, points at G; without a last pose or labels, the mean of the visible points.
Vec3 TrackingSupervisor::partial_target(const Detection& d) const {
  Vec3 sum = Vec3::Zero();
  int labelled = 0;
  for (const auto& p : d.pairs)
    if (last_cTg_ && p.label != SourceLabel::Unknown) {
      sum += p.point_mm - last_cTg_->linear() * model_g_[static_cast<std::size_t>(p.label)];
      ++labelled;
    }
  if (labelled) return sum / labelled;
  sum.setZero();
  for (const auto& p : d.pairs) sum += p.point_mm;
  return sum / static_cast<double>(d.pairs.size());
}

FlangeTwist TrackingSupervisor::step(const Detection& det, const PoseResult& pose, const Pose& wTf) {
  partial_target_c_.reset();
  if (pose.ok) {
    last_cTg_ = pose.cTg;
    was_lost_ = false;
    last_ = Tracking::Full;
    ++counts_.full_cycles;
    return servo_.track(pose.cTg);
  }
  // Also with three pairs whose pose the estimator refused: their mean still places G.
  if (!det.pairs.empty() && position_only_) {
    partial_target_c_ = partial_target(det);
    last_ = Tracking::Partial;
    ++counts_.partial_cycles;
    return servo_.track_position(*partial_target_c_);
  }
  if (!was_lost_) ++counts_.lost_events;
  was_lost_ = true;
  ++counts_.lost_cycles;
  if (on_loss_ == LossBehaviour::ReturnToInitialLocation && wTf_initial_) {
    last_ = Tracking::Returning;
    ++counts_.returning_cycles;
    return servo_.move_to(wTf, *wTf_initial_);
  }
  last_ = Tracking::Lost;
  return FlangeTwist{};  // stop on the current location
}

}  // namespace humanpt
