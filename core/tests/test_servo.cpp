// The servo law on an ideal (kinematic) arm: convergence, sign, saturation, position-only, return.
#include <humanpt/servo.hpp>

#include <gtest/gtest.h>

using namespace humanpt;

namespace {

// The flange moves exactly by the commanded twist (frame F) for one period.
Pose integrate(const Pose& wTf, const FlangeTwist& fV, double dt) {
  Pose d = Pose::Identity();
  d.translation() = fV.v_mm_s * dt;
  const double a = fV.w_rad_s.norm() * dt;
  if (a > 0) d.linear() = Eigen::AngleAxisd(a, fV.w_rad_s.normalized()).toRotationMatrix();
  return wTf * d;
}

Pose camera_mount() {
  return from_state({10, -5, 120, 0, 0, 0});  // ^F T_C
}

// TOB in the world such that the camera at identity sees it at an offset from D.
Pose tob_with_offset(const PoseServo& s, const StateVector& offset) {
  return from_state({}) * camera_mount() * s.cTd() * from_state(offset);
}

double run_to_convergence(ServoLaw law, int cycles, double* max_v, double* max_w_deg) {
  ServoParams p;
  p.law = law;
  PoseServo servo(p, camera_mount());
  const Pose wTg = tob_with_offset(servo, {40, -25, 60, 12, -8, 15});
  Pose wTf = Pose::Identity();
  *max_v = 0, *max_w_deg = 0;
  for (int k = 0; k < cycles; ++k) {
    const Pose cTg = (wTf * camera_mount()).inverse() * wTg;
    const FlangeTwist v = servo.track(cTg);
    *max_v = std::max(*max_v, v.v_mm_s.norm());
    *max_w_deg = std::max(*max_w_deg, rad2deg(v.w_rad_s.norm()));
    wTf = integrate(wTf, v, 0.028);
  }
  const Pose cTg = (wTf * camera_mount()).inverse() * wTg;
  return (servo.cTd().inverse() * cTg).translation().norm() +
         rotation_angle_deg(servo.cTd().linear(), cTg.linear());
}

}  // namespace

TEST(PoseServo, PbvsConvergesFromAnOffset) {
  double v, w;
  // gain 1.5/s, 28 ms: the error falls by e^-1.5 per second; 400 cycles = 11 s.
  EXPECT_LT(run_to_convergence(ServoLaw::Pbvs, 400, &v, &w), 1e-3);
  EXPECT_LE(v, 100.0 + 1e-9);
  EXPECT_LE(w, 60.0 + 1e-9);
}

TEST(PoseServo, PaperYawPitchRollLawConverges) {
  double v, w;
  EXPECT_LT(run_to_convergence(ServoLaw::YawPitchRoll, 400, &v, &w), 1e-3);
}

TEST(PoseServo, MovesTheCameraTowardsTheTob) {
  ServoParams p;
  PoseServo servo(p, Pose::Identity());
  Pose cTg = servo.cTd();
  cTg.translation() += Vec3(10, 0, 0);  // TOB 10 mm to the right of D
  const FlangeTwist v = servo.track(cTg);
  EXPECT_GT(v.v_mm_s.x(), 0);
  EXPECT_NEAR(v.v_mm_s.y(), 0, 1e-9);
  EXPECT_NEAR(v.w_rad_s.norm(), 0, 1e-9);
  EXPECT_NEAR(servo.last_error_mm(), 10, 1e-9);
}

TEST(PoseServo, NeverCommandsMoreThanTheLimits) {
  ServoParams p;
  p.max_linear_mm_s = 100;
  p.max_angular_deg_s = 60;
  for (ServoLaw law : {ServoLaw::Pbvs, ServoLaw::YawPitchRoll}) {
    p.law = law;
    PoseServo servo(p, camera_mount());
    const Pose far = from_state({5000, -3000, 9000, 170, 80, -170});
    const FlangeTwist v = servo.track(far);
    EXPECT_LE(v.v_mm_s.norm(), 100 + 1e-9);
    EXPECT_LE(rad2deg(v.w_rad_s.norm()), 60 + 1e-9);
  }
  Pose nan = Pose::Identity();
  nan.translation() = Vec3(NAN, 0, 600);
  PoseServo servo(p, camera_mount());
  const FlangeTwist v = servo.track(nan);
  EXPECT_EQ(v.v_mm_s.norm(), 0);  // a broken measurement never moves the robot
}

TEST(PoseServo, PositionOnlyDoesNotRotate) {
  PoseServo servo(ServoParams{}, camera_mount());
  const FlangeTwist v = servo.track_position(Vec3(20, -10, 650));
  EXPECT_EQ(v.w_rad_s.norm(), 0);
  EXPECT_GT(v.v_mm_s.norm(), 0);
}

TEST(PoseServo, MoveToReachesTheInitialLocation) {
  PoseServo servo(ServoParams{}, camera_mount());
  const Pose goal = from_state({100, -50, 30, 20, -10, 5});
  Pose wTf = Pose::Identity();
  for (int k = 0; k < 600; ++k) wTf = integrate(wTf, servo.move_to(wTf, goal), 0.028);
  EXPECT_LT((wTf.translation() - goal.translation()).norm(), 0.01);
  EXPECT_LT(rotation_angle_deg(wTf.linear(), goal.linear()), 0.01);
}

TEST(Saturate, KeepsTheDirection) {
  FlangeTwist t;
  t.v_mm_s = Vec3(300, 400, 0);
  const FlangeTwist s = saturate(t, 100, 1);
  EXPECT_NEAR(s.v_mm_s.norm(), 100, 1e-9);
  EXPECT_NEAR(s.v_mm_s.x() / s.v_mm_s.y(), 0.75, 1e-12);
}
