#pragma once
// The PUMA 762 kinematics offered to the host as the ArmKinematics capability (interfaces.hpp), in the
// world frame W: ^W T_F = ^W T_B forward(q). Used by the simulated arm and by the ALTER robot.
#include <humanpt/interfaces.hpp>
#include <humanpt/sim_robot/puma_kinematics.hpp>

namespace humanpt {

class PumaArm final : public ArmKinematics {
 public:
  /// @param wTb the robot base frame B in W (the config's robot.base).
  PumaArm(const PumaKinematics& kinematics, const Pose& wTb) : kin_(kinematics), wTb_(wTb), bTw_(wTb.inverse()) {}
  int joint_count() const override { return 6; }
  Pose forward(const JointVector& q_rad) const override;
  /// PumaKinematics::inverse of (^W T_B)^-1 ^W T_F; nullopt for a seed that is not 6 finite angles.
  std::optional<JointVector> inverse(const Pose& wTf, const JointVector& seed_rad) const override;
  double limit_margin_rad(const JointVector& q_rad) const override;
  /// Of the metre-scaled Jacobian, m^3 (PumaKinematics::manipulability).
  double manipulability(const JointVector& q_rad) const override;
  const Pose& wTb() const { return wTb_; }

 private:
  PumaKinematics kin_;
  Pose wTb_, bTw_;
};

}  // namespace humanpt
