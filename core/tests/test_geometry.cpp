#include <humanpt/geometry.hpp>
#include <humanpt/features.hpp>

#include <limits>

#include <gtest/gtest.h>

using namespace humanpt;

TEST(StateVector, RoundTripThroughAPose) {
  const StateVector s{236.132, 1248.772, 85.284, -2.598, -0.883, -4.535};  // the paper's static TOB
  const StateVector r = to_state(from_state(s));
  EXPECT_NEAR(r.x_mm, s.x_mm, 1e-9);
  EXPECT_NEAR(r.yaw_deg, s.yaw_deg, 1e-9);
  EXPECT_NEAR(r.pitch_deg, s.pitch_deg, 1e-9);
  EXPECT_NEAR(r.roll_deg, s.roll_deg, 1e-9);
}

TEST(StateVector, ConventionIsRzRyRx) {
  const Pose p = from_state({0, 0, 0, 90, 0, 0});
  // yaw 90 deg about z maps x onto y
  EXPECT_NEAR((p.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 0, 1e-12);
  const Pose q = from_state({0, 0, 0, 30, 20, 10});
  const Mat3 expected = rot_z(deg2rad(30)) * rot_y(deg2rad(20)) * rot_x(deg2rad(10));
  EXPECT_NEAR((q.linear() - expected).norm(), 0, 1e-12);
}

TEST(StateVector, GimbalLockStillRoundTripsTheRotation) {
  const Pose p = from_state({0, 0, 0, 10, 90, 25});
  EXPECT_NEAR(rotation_angle_deg(from_state(to_state(p)).linear(), p.linear()), 0, 1e-6);
}

namespace humanpt {
namespace {

TEST(RotationFromVector, TurnsAboutTheAxisByTheVectorsLengthAndIsTheIdentityAtZero) {
  EXPECT_TRUE(rotation_from_vector(Vec3::Zero()).isApprox(Mat3::Identity()));
  // A quarter turn about z takes x to y.
  EXPECT_TRUE((rotation_from_vector(Vec3(0, 0, kPi / 2)) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  // The axis is fixed, the angle is the length, and the inverse is the opposite vector.
  const Vec3 r(0.3, -0.2, 0.5);
  const Mat3 R = rotation_from_vector(r);
  EXPECT_TRUE((R * r).isApprox(r, 1e-12));
  EXPECT_NEAR(rotation_angle_deg(Mat3::Identity(), R), rad2deg(r.norm()), 1e-9);
  EXPECT_TRUE((R * rotation_from_vector(-r)).isApprox(Mat3::Identity(), 1e-12));
}

}  // namespace
}  // namespace humanpt

TEST(Geometry, FiniteRigidRefusesNonFiniteAndNonOrthonormalTransforms) {
  Pose p = from_state({10, -20, 30, 40, -50, 60});
  EXPECT_TRUE(is_finite_rigid(p));
  Pose nan_t = p;
  nan_t.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(is_finite_rigid(nan_t));
  Pose inf_r = p;
  inf_r.matrix()(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(is_finite_rigid(inf_r));
  Pose scaled = p;
  scaled.linear() *= 1.001;  // a scaled rotation: R R^T - I has norm ~0.0035
  EXPECT_FALSE(is_finite_rigid(scaled));
  EXPECT_TRUE(is_finite_rigid(scaled, 1e-2));
}

TEST(Geometry, DetectionAllFiniteChecksBlobsAndEveryPairPoint) {
  Detection d;
  d.blobs.resize(2);
  d.pairs.resize(1);
  EXPECT_TRUE(d.all_finite());
  d.pairs[0].left_px.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(d.all_finite());
  d.pairs[0].left_px.x() = 1;
  d.blobs[1].centre_px.y() = -std::numeric_limits<double>::infinity();
  EXPECT_FALSE(d.all_finite());
  d.blobs[1].centre_px.y() = 1;
  d.pairs[0].point_mm.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(d.all_finite());
}
