#include <humanpt/sim_robot/puma_kinematics.hpp>

#include <Eigen/LU>
#include <Eigen/Cholesky>

#include <cmath>

namespace humanpt {
namespace {

struct DhRow {
  double alpha_rad, a_mm, d_mm;
};

const std::array<DhRow, 6> kDh{{
    {0, 0, 0},
    {-kPi / 2, 0, 0},
    {0, puma762::kA2_mm, puma762::kD3_mm},
    {-kPi / 2, 0, puma762::kD4_mm},
    {kPi / 2, 0, 0},
    {-kPi / 2, 0, 0},
}};

// RotX(alpha) TransX(a) RotZ(q) TransZ(d), written out.
Pose dh_link(const DhRow& row, double q_rad) {
  const double ca = std::cos(row.alpha_rad), sa = std::sin(row.alpha_rad);
  const double cq = std::cos(q_rad), sq = std::sin(q_rad);
  Pose t = Pose::Identity();
  t.linear() << cq, -sq, 0, sq * ca, cq * ca, -sa, sq * sa, cq * sa, ca;
  t.translation() << row.a_mm, -sa * row.d_mm, ca * row.d_mm;
  return t;
}

// Rows scaled to metres for the damped solves (see puma762::kDlsLength_mm).
const Eigen::DiagonalMatrix<double, 6> kDlsScale = [] {
  Eigen::Matrix<double, 6, 1> s;
  s << Vec3::Constant(1.0 / puma762::kDlsLength_mm), Vec3::Ones();
  return Eigen::DiagonalMatrix<double, 6>(s);
}();

Joints damped_solve(const Jacobian6& Js, const Twist& vs, double lambda2) {
  if (lambda2 <= 0) return Js.partialPivLu().solve(vs);
  const Jacobian6 a = Js * Js.transpose() + lambda2 * Jacobian6::Identity();
  return Js.transpose() * a.ldlt().solve(vs);
}

double wrap_to_limits(double q, double lo, double hi) {
  // A solution outside the limits may be inside them one turn away (joints 4 and 6 span > 360 deg).
  for (const double shift : {0.0, 2 * kPi, -2 * kPi})
    if (q + shift >= lo && q + shift <= hi) return q + shift;
  return q;
}

}  // namespace

JointLimits JointLimits::puma762() {
  JointLimits l;
  for (int i = 0; i < 6; ++i) {
    l.upper_rad[i] = deg2rad(puma762::kJointLimit_deg[i]);
    l.lower_rad[i] = -l.upper_rad[i];
  }
  return l;
}

PumaKinematics::PumaKinematics(const JointLimits& limits) : limits_(limits) {}

std::array<Pose, 7> PumaKinematics::frames(const Joints& q_rad) const {
  std::array<Pose, 7> out;
  Pose t = Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    t = t * dh_link(kDh[i], q_rad[i]);
    out[i] = t;
  }
  out[6] = t * Eigen::Translation3d(0, 0, puma762::kFlange_mm);
  return out;
}

Pose PumaKinematics::forward(const Joints& q_rad) const { return frames(q_rad)[6]; }

Jacobian6 PumaKinematics::jacobian(const Joints& q_rad) const {
  const auto f = frames(q_rad);
  const Vec3 p_flange = f[6].translation();
  Jacobian6 j;
  for (int i = 0; i < 6; ++i) {
    const Vec3 z = f[i].linear().col(2);
    j.block<3, 1>(0, i) = z.cross(p_flange - f[i].translation());
    j.block<3, 1>(3, i) = z;
  }
  return j;
}

double PumaKinematics::manipulability(const Joints& q_rad) const {
  return std::abs((kDlsScale * jacobian(q_rad)).determinant());
}

DlsSolution PumaKinematics::dls(const Joints& q_rad, const Twist& bV, double lambda_max,
                                double manipulability_threshold) const {
  const auto& s = kDlsScale;
  const Jacobian6 Js = s * jacobian(q_rad);
  DlsSolution out;
  out.manipulability = std::abs(Js.determinant());
  double lambda2 = 0;
  if (out.manipulability < manipulability_threshold) {
    // Nakamura-style damping: zero at the threshold, lambda_max at the singularity, smooth in between.
    const double r = out.manipulability / manipulability_threshold;
    lambda2 = (1 - r * r) * lambda_max * lambda_max;
  }
  out.lambda = std::sqrt(lambda2);
  out.q_dot_rad_s = damped_solve(Js, s * bV, lambda2);
  return out;
}

Twist pose_error(const Pose& from, const Pose& to) {
  Twist e;
  e.head<3>() = to.translation() - from.translation();
  const Eigen::AngleAxisd aa(Mat3(to.linear() * from.linear().transpose()));
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

std::optional<Joints> PumaKinematics::inverse(const Pose& bTf, const Joints& seed) const {
  constexpr int kMaxIterations = 200;
  constexpr double kPositionTol_mm = 1e-6, kRotationTol_rad = 1e-9;
  constexpr double kMaxStep_rad = 0.5;  // keeps a far seed from jumping branches
  const auto& s = kDlsScale;

  Joints q = seed;
  Twist e = pose_error(forward(q), bTf);
  double mu2 = 1e-6;  // Levenberg-Marquardt damping, adapted below
  const auto converged = [&] {
    return e.head<3>().norm() < kPositionTol_mm && e.tail<3>().norm() < kRotationTol_rad;
  };
  for (int it = 0; it < kMaxIterations && !converged(); ++it) {
    Joints dq = damped_solve(s * jacobian(q), s * e, mu2);
    const double largest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(largest)) return std::nullopt;
    if (largest > kMaxStep_rad) dq *= kMaxStep_rad / largest;
    const Joints q_try = q + dq;
    const Twist e_try = pose_error(forward(q_try), bTf);
    if ((s * e_try).norm() < (s * e).norm()) {
      q = q_try;
      e = e_try;
      mu2 = std::max(mu2 * 0.1, 1e-12);
    } else {
      mu2 = std::min(mu2 * 10, 1.0);
    }
  }
  if (!converged()) return std::nullopt;
  for (int i = 0; i < 6; ++i) q[i] = wrap_to_limits(q[i], limits_.lower_rad[i], limits_.upper_rad[i]);
  if (!within_limits(q)) return std::nullopt;
  return q;
}

bool PumaKinematics::within_limits(const Joints& q_rad, double margin_rad) const {
  for (int i = 0; i < 6; ++i)
    if (!(q_rad[i] >= limits_.lower_rad[i] + margin_rad && q_rad[i] <= limits_.upper_rad[i] - margin_rad))
      return false;
  return true;
}

}  // namespace humanpt
