// PUMA 762 kinematics: forward, Jacobian, manipulability, damped least squares, inverse.
#include <humanpt/sim_robot/puma_kinematics.hpp>

#include <gtest/gtest.h>

#include <random>

namespace humanpt {
namespace {

constexpr double kA2_m = puma762::kA2_mm / 1000, kD4_m = puma762::kD4_mm / 1000;

Joints deg(double a, double b, double c, double d, double e, double f) {
  return (Joints() << a, b, c, d, e, f).finished() * (kPi / 180);
}

// Uniform inside the limits less `margin_rad`.
Joints random_joints(std::mt19937& rng, const PumaKinematics& k, double margin_rad) {
  Joints q;
  for (int i = 0; i < 6; ++i) {
    std::uniform_real_distribution<double> u(k.limits().lower_rad[i] + margin_rad, k.limits().upper_rad[i] - margin_rad);
    q[i] = u(rng);
  }
  return q;
}

Twist random_unit_twist(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Twist v;
  for (int i = 0; i < 6; ++i) v[i] = n(rng);
  return v.normalized();
}

// The Jacobian's metre-scaled rows, as the DLS uses them.
Twist to_metres(Twist v) {
  v.head<3>() /= puma762::kDlsLength_mm;
  return v;
}

TEST(PumaForward, ZeroConfigurationMatchesHandDerivation) {
  // q = 0: T12 = RotX(-90) turns y2 to -z_B; T23 goes a2 along x2 and d3 along z2 = +y_B, so the elbow
  // frame is at (650, 190, 0). T34 = RotX(-90) TransZ(d4): d4 along z4 = -z_B -> wrist centre
  // (650, 190, -600), R_B4 = RotX(-180). T45 T56 = RotX(90) RotX(-90) = I, so R_BF = diag(1, -1, -1)
  // and the flange is 125 mm further along z_F = -z_B: (650, 190, -725).
  const Pose bTf = PumaKinematics().forward(Joints::Zero());
  EXPECT_LT((bTf.translation() - Vec3(650, 190, -725)).norm(), 1e-9);
  EXPECT_LT((bTf.linear() - Vec3(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-12);
}

TEST(PumaForward, JointOneTurnsTheArmAboutBaseZ) {
  // q1 = 90 deg turns the q = 0 result about z_B: (650, 190, -725) -> (-190, 650, -725).
  const Pose bTf = PumaKinematics().forward(deg(90, 0, 0, 0, 0, 0));
  EXPECT_LT((bTf.translation() - Vec3(-190, 650, -725)).norm(), 1e-9);
}

TEST(PumaJacobian, MatchesFiniteDifferencesOfForward) {
  // Central differences, h = 1e-6 rad; each column within 1e-4 of its norm (or of 1 for tiny columns).
  const PumaKinematics k;
  std::mt19937 rng(1);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Joints q = random_joints(rng, k, 0);
    const Jacobian6 j = k.jacobian(q);
    for (int i = 0; i < 6; ++i) {
      Joints dq = Joints::Zero();
      dq[i] = h;
      const Pose plus = k.forward(q + dq), minus = k.forward(q - dq);
      Twist col = pose_error(minus, plus) / (2 * h);
      const double scale = std::max(j.col(i).norm(), 1.0);
      EXPECT_LT((col - j.col(i)).norm() / scale, 1e-4) << "trial " << trial << " joint " << i + 1;
    }
  }
}

TEST(PumaManipulability, MatchesClosedForm) {
  // |det Js| = a2 d4 |c3| |a2 c2 - d4 s23| |s5| in metres: elbow, shoulder and wrist factors.
  const PumaKinematics k;
  std::mt19937 rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const Joints q = random_joints(rng, k, 0);
    const double expected = kA2_m * kD4_m * std::abs(std::cos(q[2])) *
                            std::abs(kA2_m * std::cos(q[1]) - kD4_m * std::sin(q[1] + q[2])) * std::abs(std::sin(q[4]));
    EXPECT_NEAR(k.manipulability(q), expected, 1e-12) << "trial " << trial;
  }
}

TEST(PumaDls, IsTheExactInverseAwayFromSingularities) {
  // Above the threshold lambda = 0 and J q_dot = v to 1e-9 relative.
  const PumaKinematics k;
  std::mt19937 rng(3);
  int checked = 0;
  while (checked < 100) {
    const Joints q = random_joints(rng, k, 0);
    if (k.manipulability(q) < 0.08) continue;
    Twist v = random_unit_twist(rng);
    v.head<3>() *= 100;  // mm/s
    const DlsSolution s = k.dls(q, v, 0.05, 0.04);
    EXPECT_EQ(s.lambda, 0);
    EXPECT_LT((k.jacobian(q) * s.q_dot_rad_s - v).norm() / v.norm(), 1e-9);
    ++checked;
  }
}

// At a singular q the rates obey the DLS bound |q_dot| <= |v_scaled| / (2 lambda_max).
void expect_bounded_at(const Joints& q) {
  const PumaKinematics k;
  const double lambda_max = 0.05;
  EXPECT_LT(k.manipulability(q), 1e-12);
  std::mt19937 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    Twist v = random_unit_twist(rng);
    v.head<3>() *= puma762::kDlsLength_mm;  // unit norm in metre-scaled units
    const DlsSolution s = k.dls(q, v, lambda_max, 0.04);
    ASSERT_TRUE(s.q_dot_rad_s.allFinite());
    EXPECT_NEAR(s.lambda, lambda_max, 1e-9);
    EXPECT_LE(s.q_dot_rad_s.norm(), to_metres(v).norm() / (2 * lambda_max) * (1 + 1e-9));
  }
}

TEST(PumaDls, StaysBoundedAtTheWristSingularity) { expect_bounded_at(deg(10, -60, -30, 20, 0, -15)); }

TEST(PumaDls, StaysBoundedAtTheElbowExtendedSingularity) { expect_bounded_at(deg(10, -60, -90, 20, 45, -15)); }

TEST(PumaDls, DampingGrowsSmoothlyTowardsTheSingularity) {
  // Approaching q5 = 0 from 20 deg: lambda is 0 above the threshold, then lambda^2 (what enters the
  // solve) rises monotonically and continuously, by < 2% of lambda_max^2 per 0.05 deg, to lambda_max^2.
  const PumaKinematics k;
  const double lambda_max = 0.05, threshold = 0.04;
  double previous2 = 0;
  for (int step = 400; step >= 0; --step) {
    const double q5_deg = 0.05 * step;
    const DlsSolution s = k.dls(deg(0, -60, -30, 0, q5_deg, 0), Twist::Ones(), lambda_max, threshold);
    const double lambda2 = s.lambda * s.lambda;
    if (s.manipulability >= threshold) {
      EXPECT_EQ(s.lambda, 0) << q5_deg;
    }
    EXPECT_GE(lambda2, previous2 - 1e-15) << q5_deg;
    EXPECT_LT(lambda2 - previous2, 0.02 * lambda_max * lambda_max) << q5_deg;
    previous2 = lambda2;
  }
  EXPECT_NEAR(previous2, lambda_max * lambda_max, 1e-15);
}

TEST(PumaInverse, RoundTripsRandomReachablePoses) {
  // Targets from random q (10 deg inside the limits, not near-singular); seeds up to ~0.2 rad away.
  // Every solve must converge: FK(result) within 1e-6 mm and 1e-9 rad of the target.
  const PumaKinematics k;
  std::mt19937 rng(5);
  std::normal_distribution<double> offset(0, 0.1);
  int solved = 0;
  while (solved < 200) {
    const Joints q = random_joints(rng, k, deg2rad(10));
    if (k.manipulability(q) < 0.02) continue;
    Joints seed = q;
    for (int i = 0; i < 6; ++i) seed[i] += offset(rng);
    const Pose target = k.forward(q);
    const auto result = k.inverse(target, seed);
    ASSERT_TRUE(result.has_value()) << "q = " << q.transpose();
    const Twist e = pose_error(k.forward(*result), target);
    EXPECT_LT(e.head<3>().norm(), 1e-6);
    EXPECT_LT(e.tail<3>().norm(), 1e-9);
    EXPECT_TRUE(k.within_limits(*result));
    ++solved;
  }
}

TEST(PumaInverse, RefusesAnUnreachablePose) {
  // 2 m from the shoulder: the reach is about 1.4 m.
  Pose far = Pose::Identity();
  far.translation() = Vec3(2000, 0, 0);
  EXPECT_FALSE(PumaKinematics().inverse(far, deg(0, -60, -30, 0, 45, 0)).has_value());
}

TEST(PumaLimits, MarginShrinksTheAllowedRange) {
  const PumaKinematics k;
  const Joints q = deg(0, 0, 0, 0, 97, 0);  // 3 deg from the 100 deg limit of joint 5
  EXPECT_TRUE(k.within_limits(q));
  EXPECT_TRUE(k.within_limits(q, deg2rad(2)));
  EXPECT_FALSE(k.within_limits(q, deg2rad(5)));
  EXPECT_FALSE(k.within_limits(deg(0, 0, 0, 0, 101, 0)));
}

}  // namespace
}  // namespace humanpt
