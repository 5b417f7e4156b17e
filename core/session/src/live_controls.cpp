#include <humanpt/session/live_controls.hpp>

#include <algorithm>
#include <cmath>

namespace humanpt {

void LiveControls::set_servo_paused(bool paused) {
  std::lock_guard<std::mutex> lock(m_);
  v_.servo_paused = paused;
  if (!paused) jog_.active = false;  // a jog never outlives the pause it was given in
}

void LiveControls::set_recording(bool on) {
  std::lock_guard<std::mutex> lock(m_);
  v_.recording = on;
}

bool LiveControls::set_dz_mm(double dz_mm) {
  if (!(dz_mm > 0 && dz_mm < 10000) || !std::isfinite(dz_mm)) return false;
  std::lock_guard<std::mutex> lock(m_);
  v_.dz_mm = dz_mm;
  return true;
}

bool LiveControls::set_record_every(int n) {
  if (n < 1 || n > 10000) return false;
  std::lock_guard<std::mutex> lock(m_);
  v_.record_every = n;
  return true;
}

void LiveControls::set_on_loss(LossBehaviour b) {
  std::lock_guard<std::mutex> lock(m_);
  v_.on_loss = b;
}

void LiveControls::set_position_only(bool allowed) {
  std::lock_guard<std::mutex> lock(m_);
  v_.position_only = allowed;
}

void LiveControls::set_speed_scale(double scale) {
  const double s = std::isnan(scale) ? 0.0 : std::clamp(scale, 0.0, 1.0);
  std::lock_guard<std::mutex> lock(m_);
  v_.speed_scale = s;
}

bool LiveControls::set_segmentation(const SegmentationSettings& s) {
  if (s.threshold < 0 || s.threshold > 254) return false;
  std::lock_guard<std::mutex> lock(m_);
  v_.segmentation = s;
  ++v_.segmentation_serial;
  return true;
}

bool LiveControls::jog(const Vec3& v_mm_s, const Vec3& w_rad_s, JogFrame frame, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(m_);
  if (!v_mm_s.allFinite() || !w_rad_s.allFinite()) {
    jog_.active = false;
    return false;
  }
  jog_.active = true;
  jog_.frame = frame;
  jog_.twist.v_mm_s = v_mm_s;
  jog_.twist.w_rad_s = w_rad_s;
  jog_stamp_ = now;
  return true;
}

void LiveControls::stop_jog() {
  std::lock_guard<std::mutex> lock(m_);
  jog_.active = false;
}

LiveControls::Values LiveControls::values() const {
  std::lock_guard<std::mutex> lock(m_);
  return v_;
}

LiveControls::Jog LiveControls::jog_at(Clock::time_point now) const {
  std::lock_guard<std::mutex> lock(m_);
  Jog j = jog_;
  const double age_s = std::chrono::duration<double>(now - jog_stamp_).count();
  j.active = j.active && v_.servo_paused && age_s >= 0 && age_s <= kJogDeadman_s;
  return j;
}

FlangeTwist live_command(const FlangeTwist& servo_cmd, const LiveControls::Values& values, const LiveControls::Jog& jog,
                         const Pose& wTf, double max_linear_mm_s, double max_angular_rad_s) {
  // The scale was clamped by the setter; clamp again, since Values is a plain struct anyone can fill.
  const double scale = std::isnan(values.speed_scale) ? 0.0 : std::clamp(values.speed_scale, 0.0, 1.0);
  const double lin = std::max(0.0, max_linear_mm_s) * scale, ang = std::max(0.0, max_angular_rad_s) * scale;
  FlangeTwist out;
  if (!values.servo_paused) {
    out = servo_cmd;
    if (!out.v_mm_s.allFinite() || !out.w_rad_s.allFinite()) return FlangeTwist{};
    return saturate(out, lin, ang);
  }
  if (!jog.active) return out;
  out = jog.twist;
  if (!out.v_mm_s.allFinite() || !out.w_rad_s.allFinite() || !wTf.matrix().allFinite()) return FlangeTwist{};
  if (jog.frame == JogFrame::World) {  // world axes, about the flange origin: rotate the vectors into F
    const Mat3 fRw = wTf.linear().transpose();
    out.v_mm_s = fRw * out.v_mm_s;
    out.w_rad_s = fRw * out.w_rad_s;
  }
  return saturate(out, kJogSpeedFraction * lin, kJogSpeedFraction * ang);
}

}  // namespace humanpt
