#include <humanpt/calibration/replay_path.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace humanpt::calibration {

PathGeometry::PathGeometry(const std::vector<PathSample>& samples) {
  if (samples.size() < 2) throw std::invalid_argument("a path needs at least 2 samples");
  for (const auto& s : samples) poses_.push_back(from_state(s.X_WP));
  cum_mm_.push_back(0);
  for (std::size_t i = 1; i < poses_.size(); ++i) {
    const double dp = (poses_[i].translation() - poses_[i - 1].translation()).norm();
    const double dr = deg2rad(rotation_angle_deg(poses_[i].linear(), poses_[i - 1].linear()));
    cum_mm_.push_back(cum_mm_.back() + std::max(dp, kRotationLength_mm_per_rad * dr));
  }
}

Pose PathGeometry::at(double s_mm) const {
  const double s = std::clamp(s_mm, 0.0, length_mm());
  const auto it = std::upper_bound(cum_mm_.begin(), cum_mm_.end(), s);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - cum_mm_.begin()), 1, poses_.size() - 1);
  const double len = cum_mm_[i] - cum_mm_[i - 1];
  const double f = len > 0 ? (s - cum_mm_[i - 1]) / len : 1.0;
  Pose p = Pose::Identity();
  p.translation() = (1 - f) * poses_[i - 1].translation() + f * poses_[i].translation();
  const Eigen::Quaterniond q0(poses_[i - 1].linear()), q1(poses_[i].linear());
  p.linear() = q0.slerp(f, q1).toRotationMatrix();
  return p;
}

TrapezoidProfile::TrapezoidProfile(double length_mm, double speed_mm_s, double accel_mm_s2)
    : length_mm_(std::max(0.0, length_mm)), v_(std::min(speed_mm_s, kMaxReplaySpeed_mm_s)), a_(accel_mm_s2) {
  if (!(speed_mm_s > 0) || !(accel_mm_s2 > 0))
    throw std::invalid_argument("replay speed and acceleration must be > 0");
  // Too short to reach v: a triangle whose peak speed is sqrt(a L).
  if (length_mm_ < v_ * v_ / a_) v_ = std::sqrt(a_ * length_mm_);
  t_ramp_s_ = v_ / a_;
  duration_s_ = v_ > 0 ? length_mm_ / v_ + t_ramp_s_ : 0;
}

double TrapezoidProfile::s_at(double t) const {
  if (t <= 0) return 0;
  if (t >= duration_s_) return length_mm_;
  if (t < t_ramp_s_) return 0.5 * a_ * t * t;
  const double td = duration_s_ - t;
  if (td < t_ramp_s_) return length_mm_ - 0.5 * a_ * td * td;
  return 0.5 * a_ * t_ramp_s_ * t_ramp_s_ + v_ * (t - t_ramp_s_);
}

double TrapezoidProfile::v_at(double t) const {
  if (t <= 0 || t >= duration_s_) return 0;
  return std::min({v_, a_ * t, a_ * (duration_s_ - t)});
}

std::vector<double> PathGeometry::corners(double min_turn_deg, double chord_mm) const {
  std::vector<double> out;
  const std::size_t n = poses_.size();
  double best_turn = 0, best_s = -1;
  auto flush = [&] {
    if (best_s >= 0) out.push_back(best_s);
    best_s = -1, best_turn = 0;
  };
  std::size_t j = 0, k = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec3 p = poses_[i].translation();
    // j: the last sample at least chord_mm before i; k: the first at least chord_mm after i.
    while (j + 1 < i && (p - poses_[j + 1].translation()).norm() >= chord_mm) ++j;
    if ((p - poses_[j].translation()).norm() < chord_mm) continue;
    k = std::max(k, i + 1);
    while (k < n && (poses_[k].translation() - p).norm() < chord_mm) ++k;
    if (k >= n) break;
    const Vec3 in = p - poses_[j].translation(), out_dir = poses_[k].translation() - p;
    const double turn = rad2deg(std::acos(std::clamp(in.normalized().dot(out_dir.normalized()), -1.0, 1.0)));
    if (best_s >= 0 && cum_mm_[i] - best_s > chord_mm) flush();
    if (turn > min_turn_deg && turn > best_turn) best_turn = turn, best_s = cum_mm_[i];
  }
  flush();
  return out;
}

StopProfile::StopProfile(double length_mm, const std::vector<double>& stops_mm, double speed_mm_s, double accel_mm_s2) {
  std::vector<double> at{0};
  for (double s : stops_mm)
    if (s > at.back() && s < length_mm) at.push_back(s);
  at.push_back(std::max(0.0, length_mm));
  start_s_.push_back(0);
  for (std::size_t i = 0; i + 1 < at.size(); ++i) {
    pieces_.emplace_back(at[i + 1] - at[i], speed_mm_s, accel_mm_s2);
    from_mm_.push_back(at[i]);
    start_s_.push_back(start_s_.back() + pieces_.back().duration_s());
  }
  from_mm_.push_back(at.back());
}

double StopProfile::speed_mm_s() const {
  double v = 0;
  for (const auto& p : pieces_) v = std::max(v, p.speed_mm_s());
  return v;
}

double StopProfile::s_at(double t) const {
  if (t <= 0) return 0;
  if (t >= duration_s()) return from_mm_.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(start_s_.begin(), start_s_.end(), t) - start_s_.begin()) - 1;
  return from_mm_[i] + pieces_[i].s_at(t - start_s_[i]);
}

double StopProfile::v_at(double t) const {
  if (t <= 0 || t >= duration_s()) return 0;
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(start_s_.begin(), start_s_.end(), t) - start_s_.begin()) - 1;
  return pieces_[i].v_at(t - start_s_[i]);
}

std::optional<ReachFailure> dry_run(const PathGeometry& path, const Pose& fTt, const ArmKinematics& arm,
                                    const ArmKinematics::JointVector& seed, const ReachLimits& limits,
                                    std::vector<ArmKinematics::JointVector>* joints) {
  ArmKinematics::JointVector q = seed;
  const Pose tTf = fTt.inverse();
  if (joints) joints->clear();
  auto check = [&](std::size_t i, const Pose& wTt, const std::string& where) -> std::optional<ReachFailure> {
    auto fail = [&](const std::string& why) { return ReachFailure{i, to_state(wTt), where + why}; };
    if (!wTt.matrix().allFinite()) return fail("not a finite pose");
    const auto sol = arm.inverse(wTt * tTf, q);
    if (!sol) return fail("no inverse kinematics solution (out of reach or outside the joint limits)");
    if (arm.limit_margin_rad(*sol) < deg2rad(limits.joint_margin_deg))
      return fail("a joint within " + std::to_string(limits.joint_margin_deg) + " deg of its limit");
    const double w = arm.manipulability(*sol);
    if (w < limits.min_manipulability)
      return fail("manipulability " + std::to_string(w) + " < " + std::to_string(limits.min_manipulability) +
                  " (near a singularity)");
    q = *sol;  // the next solve starts from here: the arm's branch cannot jump between samples
    return std::nullopt;
  };
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0 && limits.step_mm > 0) {
      const std::string where = "between samples " + std::to_string(i - 1) + " and " + std::to_string(i) + ": ";
      for (double s = path.s_of(i - 1) + limits.step_mm; s < path.s_of(i); s += limits.step_mm)
        if (auto f = check(i, path.at(s), where)) return f;
    }
    if (auto f = check(i, path.sample(i), "")) return f;
    if (joints) joints->push_back(q);
  }
  return std::nullopt;
}

std::string describe(const ReachFailure& f) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "sample %zu (%.2f %.2f %.2f mm, %.2f %.2f %.2f deg): ", f.index, f.X_WT.x_mm,
                f.X_WT.y_mm, f.X_WT.z_mm, f.X_WT.yaw_deg, f.X_WT.pitch_deg, f.X_WT.roll_deg);
  return buf + f.reason;
}

}  // namespace humanpt::calibration
