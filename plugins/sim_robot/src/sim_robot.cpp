#include <humanpt/sim_robot/sim_robot.hpp>

#include "ode_arm.hpp"

#include <humanpt/config.hpp>
#include <humanpt/plugin_api.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanpt {
namespace {

constexpr double kMaxStopTime_s = 0.5;
constexpr double kRestSpeed_mm_s = 0.01;
constexpr double kRestRate_rad_s = 1e-5;
// The final motion check aims just under the limits: the physics may add a little.
constexpr double kPeriodMotionTarget = 0.995;
// Joint position loop around ODE's velocity motors, as a real controller servos interpolated
// setpoints: the torque-limited motors lag when the rates change; without the loop the lag of the
// heavy joints (2 and 3 reversing) put one period's flange motion 2.8% over the speed limit.
constexpr double kTrackingGain_1_s = 150;

OdeArmParams arm_params(const SimRobotParams& p, const Joints& q_rad) {
  OdeArmParams a;
  a.q0_rad = q_rad;
  a.torque_limits_nm = p.torque_limits_nm;
  a.limits = p.limits;
  a.gravity = p.gravity;
  return a;
}

// Scales v so that |v| <= limit; true when it had to.
bool clamp_norm(Eigen::Ref<Vec3> v, double limit) {
  const double n = v.norm();
  if (n <= limit) return false;
  v *= limit / n;
  return true;
}

}  // namespace

SimRobot::SimRobot(const SimRobotParams& params)
    : p_(params),
      kinematics_(params.limits),
      arm_(std::make_unique<OdeArm>(kinematics_, arm_params(params, params.q0_rad))),
      steps_per_period_(static_cast<int>(std::lround(params.period_s / params.physics_step_s))) {}

SimRobot::SimRobot(const Config& config) : SimRobot(SimRobotParams::from_config(config)) {}

SimRobot::SimRobot(const ComponentContext& ctx)
    : SimRobot(ctx.config ? SimRobotParams::from_config(*ctx.config)
                          : throw ConfigError("sim_robot: the component needs a config (robot: section)")) {}

SimRobot::~SimRobot() = default;

RobotStatus SimRobot::start() {
  time_s_ = 0;
  command_flags_ = 0;
  q_dot_ref_rad_s_.setZero();
  arm_->set_rates(Joints::Zero());
  last_error_.clear();
  return RobotStatus::Ok;
}

RobotStatus SimRobot::read(RobotState& state) {
  const Joints q = arm_->joints();
  state.wTf = p_.wTb * kinematics_.forward(q);
  state.stamp_s = time_s_;
  state.q_rad.assign(q.data(), q.data() + q.size());
  state.flags = command_flags_;
  // A small tolerance: a joint stopped at the margin boundary counts as inside the margin.
  if (!kinematics_.within_limits(q, p_.joint_limit_margin_rad + 1e-9)) state.flags |= kNearJointLimit;
  if (kinematics_.manipulability(q) < p_.manipulability_threshold) state.flags |= kNearSingularity;
  return RobotStatus::Ok;
}

RobotStatus SimRobot::command(const FlangeTwist& fV) {
  RobotStatus status = RobotStatus::Ok;
  FlangeTwist f = fV;
  if (!f.v_mm_s.allFinite() || !f.w_rad_s.allFinite()) {
    f = FlangeTwist{};
    last_error_ = "command: non-finite flange twist, replaced by zero (holding)";
    status = RobotStatus::Warning;
  }
  // The twist is about the flange origin, in F: to B it only turns (the reference point is the same).
  const Mat3 bRf = kinematics_.forward(arm_->joints()).linear();
  Twist bV;
  bV << bRf * f.v_mm_s, bRf * f.w_rad_s;
  q_dot_ref_rad_s_ = resolve(bV);
  if (!run_period(q_dot_ref_rad_s_, true)) {
    q_dot_ref_rad_s_.setZero();
    arm_->set_rates(Joints::Zero());
    last_error_ = "command: the physics failed (ODE step error or non-finite state)";
    return RobotStatus::Fault;
  }
  return status;
}

Joints SimRobot::resolve(const Twist& bV_in) {
  command_flags_ = 0;
  Twist bV = bV_in;
  // First the Cartesian limits, so the DLS never sees more than the robot may do.
  const bool linear_clamped = clamp_norm(bV.head<3>(), p_.max_linear_mm_s);
  const bool angular_clamped = clamp_norm(bV.tail<3>(), p_.max_angular_rad_s);
  if (linear_clamped || angular_clamped) command_flags_ |= kSpeedClamped;

  const Joints q = arm_->joints();
  const DlsSolution sol = kinematics_.dls(q, bV, p_.dls_lambda_max, p_.manipulability_threshold);
  if (sol.damped()) command_flags_ |= kNearSingularity;
  Joints q_dot = sol.q_dot_rad_s.allFinite() ? sol.q_dot_rad_s : Joints::Zero();

  // All joints together, so the direction of the motion is kept.
  const double ratio = (q_dot.cwiseAbs().array() / p_.max_joint_rad_s.array()).maxCoeff();
  if (ratio > 1) {
    q_dot /= ratio;
    command_flags_ |= kSpeedClamped;
  }
  limit_acceleration(q_dot);
  guard_joint_limits(q, q_dot);
  limit_period_motion(q, q_dot);
  return q_dot;
}

void SimRobot::limit_acceleration(Joints& q_dot) {
  // The motors are torque limited: a rate change the heavy joints cannot follow within a period would
  // spoil the cancellation between joints that the DLS relies on near singularities (seen as flange
  // speeds of 3x the limit). The whole change is scaled, so its direction in joint space is kept.
  const Joints change = q_dot - q_dot_ref_rad_s_;
  const double ratio = (change.cwiseAbs().array() / (p_.max_joint_accel_rad_s2.array() * p_.period_s)).maxCoeff();
  if (ratio <= 1) return;
  q_dot = q_dot_ref_rad_s_ + change / ratio;
  command_flags_ |= kSpeedClamped;
}

void SimRobot::guard_joint_limits(const Joints& q, Joints& q_dot) {
  // A joint may approach the margin boundary only as fast as it can still brake before it, and may
  // not cross it within this period.
  const double margin = p_.joint_limit_margin_rad;
  for (int i = 0; i < 6; ++i) {
    const double room_rad = std::max(0.0, q_dot[i] > 0 ? p_.limits.upper_rad[i] - margin - q[i]
                                                       : q[i] - (p_.limits.lower_rad[i] + margin));
    const double allowed_rad_s =
        std::min(room_rad / p_.period_s, std::sqrt(2 * p_.max_joint_accel_rad_s2[i] * room_rad));
    if (std::abs(q_dot[i]) <= allowed_rad_s) continue;
    q_dot[i] = std::copysign(allowed_rad_s, q_dot[i]);
    command_flags_ |= kNearJointLimit;
  }
}

void SimRobot::limit_period_motion(const Joints& q, Joints& q_dot) {
  // The limits hold at the start of the period; over 28 ms the Jacobian changes, and the guard above
  // changed the direction. Predict the flange motion of the whole period and scale down if needed.
  const Pose bTf0 = kinematics_.forward(q);
  for (int attempt = 0; attempt < 4; ++attempt) {
    const Pose bTf1 = kinematics_.forward(q + q_dot * p_.period_s);
    const double v_mm_s = (bTf1.translation() - bTf0.translation()).norm() / p_.period_s;
    const double w_rad_s = deg2rad(rotation_angle_deg(bTf0.linear(), bTf1.linear())) / p_.period_s;
    const double excess = std::max(v_mm_s / p_.max_linear_mm_s, w_rad_s / p_.max_angular_rad_s);
    if (excess <= 1) return;
    q_dot *= kPeriodMotionTarget / excess;
    command_flags_ |= kSpeedClamped;
  }
}

bool SimRobot::run_period(const Joints& q_dot, bool track_setpoints) {
  // Setpoints q_start + q_dot t; the correction is capped so a blocked joint cannot wind up.
  const Joints q_start = arm_->joints();
  const Joints cap = p_.max_joint_rad_s;
  arm_->set_rates(q_dot);
  for (int k = 0; k < steps_per_period_; ++k) {
    if (track_setpoints) {
      const Joints error = q_start + q_dot * (k * p_.physics_step_s) - arm_->joints();
      arm_->set_rates(q_dot + (kTrackingGain_1_s * error).cwiseMax(-cap).cwiseMin(cap));
    }
    if (!arm_->step(p_.physics_step_s)) return false;
  }
  time_s_ += p_.period_s;
  return true;
}

void SimRobot::stop() {
  // Zero-rate motors brake with their full torque (no setpoint to return to), period by period.
  q_dot_ref_rad_s_.setZero();
  arm_->set_rates(Joints::Zero());
  const Jacobian6 j = kinematics_.jacobian(arm_->joints());
  for (double t_s = 0; t_s < kMaxStopTime_s; t_s += p_.period_s) {
    const Joints rates = arm_->rates();
    if ((j * rates).head<3>().norm() < kRestSpeed_mm_s && rates.cwiseAbs().maxCoeff() < kRestRate_rad_s) return;
    if (!run_period(Joints::Zero(), false)) {
      last_error_ = "stop: the physics failed (ODE step error or non-finite state)";
      return;
    }
  }
  last_error_ = "stop: the arm was still moving after 0.5 s";
}

void SimRobot::set_joints(const Joints& q_rad) {
  if (!q_rad.allFinite() || !kinematics_.within_limits(q_rad))
    throw std::invalid_argument("SimRobot::set_joints: joint angles not finite or outside the joint limits");
  arm_.reset();  // one world at a time
  arm_ = std::make_unique<OdeArm>(kinematics_, arm_params(p_, q_rad));
  command_flags_ = 0;
  q_dot_ref_rad_s_.setZero();
}

Joints SimRobot::joints() const { return arm_->joints(); }

bool SimRobot::place_flange(const Pose& wTf) {
  const Pose bTf = p_.wTb.inverse() * wTf;
  // Seeds: where the arm is, the configured start, and the start turned towards the target (IK from
  // a seed on the other side of the base does not converge).
  std::vector<Joints> seeds{joints(), p_.q0_rad};
  const double towards = std::atan2(bTf.translation().y(), bTf.translation().x());
  for (double dq1 : {0.0, 0.3, -0.3}) {
    Joints q = p_.q0_rad;
    q(0) = towards + dq1;
    seeds.push_back(q);
  }
  for (const Joints& seed : seeds) {
    const auto q = kinematics_.inverse(bTf, seed);
    if (q && kinematics_.within_limits(*q, p_.joint_limit_margin_rad)) {
      set_joints(*q);
      return true;
    }
  }
  return false;
}

}  // namespace humanpt
