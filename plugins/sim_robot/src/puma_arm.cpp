#include <humanpt/sim_robot/puma_arm.hpp>

#include <algorithm>
#include <stdexcept>
#include <limits>

namespace humanpt {
namespace {
bool six_finite(const ArmKinematics::JointVector& q) { return q.size() == 6 && q.allFinite(); }
}  // namespace

Pose PumaArm::forward(const JointVector& q) const {
  if (!six_finite(q)) throw std::invalid_argument("PumaArm::forward: expected 6 finite joint angles");
  return wTb_ * kin_.forward(Joints(q));
}

std::optional<ArmKinematics::JointVector> PumaArm::inverse(const Pose& wTf, const JointVector& seed) const {
  if (!six_finite(seed) || !wTf.matrix().allFinite()) return std::nullopt;
  const auto q = kin_.inverse(bTw_ * wTf, Joints(seed));
  if (!q) return std::nullopt;
  return JointVector(*q);
}

double PumaArm::limit_margin_rad(const JointVector& q) const {
  if (!six_finite(q)) return -std::numeric_limits<double>::infinity();
  double margin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i)
    margin = std::min({margin, q[i] - kin_.limits().lower_rad[i], kin_.limits().upper_rad[i] - q[i]});
  return margin;
}

double PumaArm::manipulability(const JointVector& q) const {
  return six_finite(q) ? kin_.manipulability(Joints(q)) : 0.0;
}

}  // namespace humanpt
