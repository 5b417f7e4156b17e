#pragma once
// A simulated PUMA 762 behind RobotInterface: one flange twist per ALTER period, resolved to joint rates
// by damped least squares, held on ODE velocity motors for the period. The joint angles ODE reports
// are the truth: ^W T_F = ^W T_B * forward(q_ode).
// Public API of sim_robot: the ALTER emulator (apps/alter_emulator) drives this arm directly.
#include <humanpt/interfaces.hpp>
#include <humanpt/sim_robot/puma_arm.hpp>
#include <humanpt/sim_robot/puma_kinematics.hpp>

#include <memory>
#include <string>

namespace humanpt {

class Config;
struct ComponentContext;
class OdeArm;

/// The `robot:` config section (every key optional; defaults below). Angles in the file are degrees.
struct SimRobotParams {
  double period_s = 0.028;          ///< the ALTER cycle
  double physics_step_s = 0.001;    ///< ODE step; must divide period_s
  /// Initial configuration [0, -60, -30, 0, 45, 0] deg: upper arm raised 60 deg, forearm level and
  /// pointing forward (+x_B), flange z tilted 45 deg down; ^B T_F at (1013.4, 190, 474.5) mm. Every
  /// joint is >= 45 deg from its limits and from the wrist (q5 = 0) and elbow (q3 = -90) singularities;
  /// the wrist centre is 925 mm forward of the shoulder (shoulder singularity: 0). Manipulability 0.22.
  /// (The often quoted [0, -60, 150, 0, -45, 0] is outside the +-135 deg limit of joint 3.)
  Joints q0_rad = (Joints() << 0, deg2rad(-60), deg2rad(-30), 0, deg2rad(45), 0).finished();
  Pose wTb = Pose::Identity();      ///< `base`: [x, y, z, yaw, pitch, roll] in mm / deg
  double max_linear_mm_s = 100;     ///< flange origin speed limit (the paper's controller)
  double max_angular_rad_s = deg2rad(60);
  Joints max_joint_rad_s = (Joints() << 120, 120, 120, 240, 240, 300).finished() * (kPi / 180);
  /// `max_joint_accel_deg_s2`: rate change allowed per period, [600, 450, 2000, 15000 x3] deg/s^2 by
  /// default, about a quarter of what the default torques give in the worst posture (42, 33, 187,
  /// > 6000 rad/s^2), so that the torque-limited motors follow. Lower it with torque_limits_nm.
  Joints max_joint_accel_rad_s2 = (Joints() << 600, 450, 2000, 15000, 15000, 15000).finished() * (kPi / 180);
  JointLimits limits = JointLimits::puma762();  ///< `joint_limits_deg`: 6 pairs [lower, upper]
  double joint_limit_margin_rad = deg2rad(5);  ///< a joint stops this far before its limit
  double dls_lambda_max = 0.05;                ///< units of the metre-scaled Jacobian (m/rad, rad/rad)
  double manipulability_threshold = 0.04;      ///< metre-scaled, m^3; q0 has 0.22, the maximum is 0.375
  Joints torque_limits_nm = (Joints() << 500, 500, 300, 60, 60, 40).finished();
  bool gravity = true;

  /// Reads config.section("robot") strictly (absent section = defaults).
  /// @throws ConfigError naming the key and the expected range for an unknown key or a bad value.
  static SimRobotParams from_config(const Config& config);
};

class SimRobot final : public RobotInterface, public SimulatedRobot {
 public:
  explicit SimRobot(const SimRobotParams& params);
  /// @throws ConfigError (see SimRobotParams::from_config)
  explicit SimRobot(const Config& config);
  /// Plugin factory form: uses *ctx.config. @throws ConfigError when there is no config.
  explicit SimRobot(const ComponentContext& ctx);
  ~SimRobot() override;

  /// Time back to 0, motors to zero rate. The arm stays where it is.
  RobotStatus start() override;
  /// wTf from the ODE joint angles, q_rad, stamp_s and flags (RobotFlag: those of the current joint
  /// angles, plus what the last command() clamped).
  RobotStatus read(RobotState& state) override;
  /// fV in the flange frame (mm/s, rad/s), held for one period. Clamped to max_linear_mm_s and
  /// max_angular_rad_s (kSpeedClamped), resolved by DLS (kNearSingularity when damped), joint rates
  /// scaled to max_joint_rad_s and their change to max_joint_accel_rad_s2 (kSpeedClamped), joints
  /// near the limit margin slowed or stopped (kNearJointLimit), and finally scaled so that the
  /// predicted flange motion over the period stays within the speed limits. The joints then track
  /// setpoints q0 + q_dot t on ODE's velocity motors. A non-finite fV is replaced by zero: Warning.
  /// Fault if ODE fails.
  RobotStatus command(const FlangeTwist& fV) override;
  /// Zero-rate motors (full braking torque), stepping whole periods until the flange is at rest (at
  /// most 0.5 s simulated). last_error() says so if it was not.
  void stop() override;
  double period_s() const override { return p_.period_s; }
  std::string last_error() const override { return last_error_; }

  /// Teleports the arm to q, at rest (rebuilds the ODE bodies). For tests and experiments.
  /// @throws std::invalid_argument when q is not finite or outside the joint limits.
  void set_joints(const Joints& q_rad);
  /// SimulatedRobot: inverse kinematics to ^W T_F (several seeds, joint margins kept), then set_joints.
  bool place_flange(const Pose& wTf) override;
  SimulatedRobot* simulated_robot() override { return this; }
  /// The PUMA's kinematics in W (with robot.base), for the host's dry runs.
  const ArmKinematics* arm_kinematics() const override { return &arm_kinematics_; }
  /// Joint angles as ODE reports them, rad.
  Joints joints() const;
  /// Simulated time since start(), s.
  double time_s() const { return time_s_; }
  const SimRobotParams& params() const { return p_; }
  const PumaKinematics& kinematics() const { return kinematics_; }
  /// The ODE arm, for benchmarks and white-box tests.
  OdeArm& arm() { return *arm_; }

 private:
  Joints resolve(const Twist& bV);  // the clamping chain of command(), sets command_flags_
  void limit_acceleration(Joints& q_dot);
  void guard_joint_limits(const Joints& q, Joints& q_dot);
  void limit_period_motion(const Joints& q, Joints& q_dot);
  // One period at q_dot, optionally servoing the joints onto q_start + q_dot t. False: physics failed.
  bool run_period(const Joints& q_dot, bool track_setpoints);

  SimRobotParams p_;
  PumaKinematics kinematics_;
  PumaArm arm_kinematics_{kinematics_, p_.wTb};
  std::unique_ptr<OdeArm> arm_;
  int steps_per_period_ = 28;
  double time_s_ = 0;
  std::uint32_t command_flags_ = 0;
  Joints q_dot_ref_rad_s_ = Joints::Zero();  // joint rates of the last period's setpoints
  std::string last_error_;
};

}  // namespace humanpt
