#pragma once
// Kinematics of the PUMA arm of the paper. The paper's robot is a PUMA 761; no public source gives 761
// data, so this is the PUMA 762 as documented (PSVS_MODEL.md, "The arm"): Craig's modified DH,
// T_{i-1,i} = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(q_i) TransZ(d_i), rows i = 1..6:
//
//   i  alpha_{i-1}  a_{i-1}    d_i
//   1      0          0         0
//   2    -90          0         0
//   3      0        a2 = 650   d3 = 190
//   4    -90        a3 = 0     d4 = 600
//   5     90          0         0
//   6    -90          0         0
//   flange: 125 mm along z6 (frame F parallel to frame 6)
//
// Frame B is the base frame of this table (origin on the shoulder, z1 up). Lengths in mm, angles in
// radians. At q = 0 the upper arm points along +x_B and the forearm down along -z_B.
#include <humanpt/geometry.hpp>

#include <Eigen/Core>

#include <array>
#include <optional>

namespace humanpt {

using Joints = Eigen::Matrix<double, 6, 1>;    ///< joint angles (rad) or rates (rad/s)
using Twist = Eigen::Matrix<double, 6, 1>;     ///< (v of the flange origin [mm/s], w [rad/s])
using Jacobian6 = Eigen::Matrix<double, 6, 6>;

namespace puma762 {
constexpr double kA2_mm = 650;
constexpr double kD3_mm = 190;
constexpr double kD4_mm = 600;
constexpr double kFlange_mm = 125;
/// Default joint limits, degrees (symmetric): +-160, +-110, +-135, +-266, +-100, +-300.
constexpr std::array<double, 6> kJointLimit_deg{160, 110, 135, 266, 100, 300};
/// The damped least squares works on the Jacobian with its linear rows divided by this length, i.e. in
/// metres: linear and angular singular values are then of the same order (0.1..1.3), and `lambda` and
/// the manipulability threshold are in these units (m/rad and rad/rad rows; manipulability in m^3).
constexpr double kDlsLength_mm = 1000;
}  // namespace puma762

struct JointLimits {
  Joints lower_rad;
  Joints upper_rad;
  /// The documented PUMA 762 limits (puma762::kJointLimit_deg).
  static JointLimits puma762();
};

/// Result of one damped least-squares solve.
struct DlsSolution {
  Joints q_dot_rad_s = Joints::Zero();
  double manipulability = 0;  ///< of the metre-scaled Jacobian (see puma762::kDlsLength_mm)
  double lambda = 0;          ///< damping used; 0 away from singularities
  bool damped() const { return lambda > 0; }
};

class PumaKinematics {
 public:
  explicit PumaKinematics(const JointLimits& limits = JointLimits::puma762());

  const JointLimits& limits() const { return limits_; }

  /// ^B T_F, mm.
  Pose forward(const Joints& q_rad) const;
  /// ^B T_1 .. ^B T_6 (the DH frames; joint i turns about z of frame i) and ^B T_F last, mm.
  std::array<Pose, 7> frames(const Joints& q_rad) const;

  /// Geometric Jacobian in B: rows 0-2 the velocity of the flange origin [mm/s per rad/s], rows 3-5
  /// the angular velocity [rad/s per rad/s].
  Jacobian6 jacobian(const Joints& q_rad) const;

  /// sqrt(det(Js Js^T)) = |det Js| with Js the metre-scaled Jacobian, in m^3; in closed form
  /// a2 d4 |c3| |a2 c2 - d4 s23| |s5|. Zero at the wrist (q5 = 0), elbow (q3 = +-90 deg: forearm in
  /// line with the upper arm) and shoulder (wrist centre on the z1 axis) singularities; at most 0.375
  /// (q3 = -19.4 deg, q5 = +-90 deg).
  double manipulability(const Joints& q_rad) const;

  /// Joint rates for a base-frame twist bV by damped least squares on the metre-scaled Jacobian:
  /// q_dot = Js^T (Js Js^T + lambda^2 I)^-1 bVs with lambda^2 = (1 - (w/w0)^2) lambda_max^2 when the
  /// manipulability w < w0 and 0 otherwise (the exact inverse). |q_dot| <= |bVs| / (2 lambda).
  DlsSolution dls(const Joints& q_rad, const Twist& bV, double lambda_max, double manipulability_threshold) const;
  Joints dls_rates(const Joints& q_rad, const Twist& bV, double lambda_max,
                   double manipulability_threshold) const {
    return dls(q_rad, bV, lambda_max, manipulability_threshold).q_dot_rad_s;
  }

  /// Joint angles reaching bTf, by Levenberg-Marquardt on the pose error started from `seed` (so it
  /// stays on the seed's arm/elbow/wrist branch when it can). Joints are shifted by 2 pi where that
  /// brings them inside the limits. Converged means position error < 1e-6 mm and rotation < 1e-9 rad.
  /// @return nullopt when it does not converge (unreachable pose) or the solution violates the limits.
  std::optional<Joints> inverse(const Pose& bTf, const Joints& seed) const;

  /// Every joint at least `margin_rad` inside its limits.
  bool within_limits(const Joints& q_rad, double margin_rad = 0) const;

 private:
  JointLimits limits_;
};

/// The 6-vector pose error (position [mm], rotation vector [rad]) taking `from` to `to`, in B.
Twist pose_error(const Pose& from, const Pose& to);

}  // namespace humanpt
