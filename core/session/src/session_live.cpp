#include "session_live.hpp"

#include <cmath>

namespace humanpt {

LiveLink::LiveLink(std::shared_ptr<LiveControls> controls, std::shared_ptr<SnapshotSlot> view, PoseServo& servo,
                   TrackingSupervisor& supervisor, int record_every, bool position_only, const SegmentationSettings* seg)
    : controls_(std::move(controls)),
      view_(std::move(view)),
      servo_(servo),
      supervisor_(supervisor),
      record_every_(record_every),
      position_only_(position_only),
      has_tuning_(seg != nullptr),
      seg_(seg ? *seg : SegmentationSettings{}) {}

void LiveLink::begin_cycle(Clock::time_point now, std::optional<SegmentationSettings>& seg_due) {
  if (last_start_) {
    wall_period_s_ = std::chrono::duration<double>(now - *last_start_).count();
    periods_[n_periods_++ % periods_.size()] = wall_period_s_;
  }
  last_start_ = now;
  seg_due.reset();
  if (!controls_) return;
  values_ = controls_->values();
  if (values_.dz_mm && *values_.dz_mm != servo_.params().dz_mm) servo_.set_dz_mm(*values_.dz_mm);
  if (values_.on_loss) supervisor_.set_loss_behaviour(*values_.on_loss);
  if (values_.position_only) supervisor_.set_position_only(position_only_ = *values_.position_only);
  if (values_.record_every) record_every_ = *values_.record_every;
  if (values_.segmentation && values_.segmentation_serial != seg_serial_) {
    seg_serial_ = values_.segmentation_serial;
    if (has_tuning_) seg_due = *values_.segmentation;
    else tuning_error_ = "the detector does not accept changes while running";
  }
}

void LiveLink::segmentation_result(const SegmentationSettings& s, const std::string& error) {
  tuning_error_ = error;
  if (error.empty()) seg_ = s;
}

FlangeTwist LiveLink::command(const FlangeTwist& servo_cmd, const Pose& wTf, double max_linear_mm_s,
                              double max_angular_rad_s) {
  const double scale = controls_ ? values_.speed_scale : 1.0;
  limit_linear_mm_s_ = max_linear_mm_s * scale;
  limit_angular_deg_s_ = rad2deg(max_angular_rad_s) * scale;
  if (!controls_) {
    jogging_ = false;
    return saturate(servo_cmd, max_linear_mm_s, max_angular_rad_s);
  }
  const LiveControls::Jog jog = controls_->jog_at(Clock::now());
  jogging_ = jog.active;
  return live_command(servo_cmd, values_, jog, wTf, max_linear_mm_s, max_angular_rad_s);
}

void LiveLink::fill(CycleReadout& r) const {
  r.wall_period_s = wall_period_s_;
  const std::size_t n = std::min(n_periods_, periods_.size());
  if (n > 1) {
    double mean = 0, sq = 0;
    for (std::size_t i = 0; i < n; ++i) mean += periods_[i];
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) sq += (periods_[i] - mean) * (periods_[i] - mean);
    r.jitter_s = std::sqrt(sq / static_cast<double>(n - 1));
  }
  r.limit_linear_mm_s = limit_linear_mm_s_;
  r.limit_angular_deg_s = limit_angular_deg_s_;
  r.recording = values_.recording || !controls_;
  r.servo_paused = controls_ && values_.servo_paused;
  r.jogging = jogging_;
  r.dz_mm = servo_.params().dz_mm;
  r.record_every = record_every_;
  r.on_loss = supervisor_.loss_behaviour();
  r.position_only = position_only_;
  r.has_tuning = has_tuning_;
  r.segmentation = seg_;
}

}  // namespace humanpt
