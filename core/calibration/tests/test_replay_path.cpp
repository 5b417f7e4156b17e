#include <humanpt/calibration/replay_path.hpp>

#include <humanpt/test/line_path.hpp>

#include <gtest/gtest.h>

using namespace humanpt;
using namespace humanpt::calibration;

using humanpt::test::line_path;

TEST(TrapezoidProfile, NeverExceedsSpeedOrAccelerationAtAnyStep) {
  const double dt = 0.028;
  for (double length : {0.5, 20.0, 451.0, 2000.0}) {
    for (double v : {15.0, 100.0, 250.0}) {  // 250 is capped at 100
      const TrapezoidProfile prof(length, v, 40);
      const double v_max = std::min(v, kMaxReplaySpeed_mm_s);
      double prev_s = 0, prev_v = 0;
      const int steps = static_cast<int>(std::ceil(prof.duration_s() / dt)) + 2;
      for (int k = 1; k <= steps; ++k) {
        const double s = prof.s_at(k * dt), vel = (s - prev_s) / dt;
        ASSERT_LE(vel, v_max + 1e-9) << "length " << length << " step " << k;
        ASSERT_GE(vel, -1e-12);
        ASSERT_LE(std::abs(vel - prev_v) / dt, 40 + 1e-6) << "length " << length << " step " << k;
        ASSERT_LE(prof.v_at(k * dt), v_max + 1e-12);
        prev_s = s;
        prev_v = vel;
      }
      EXPECT_NEAR(prev_s, length, 1e-9);
    }
  }
}

// A rectangle's four sides (100 x 50 mm), sampled every 1 mm, with noise up to noise_mm on every sample.
std::vector<PathSample> square_path(double noise_mm) {
  std::vector<PathSample> out;
  const Vec3 v[] = {{0, 1000, 0}, {100, 1000, 0}, {100, 1000, 50}, {0, 1000, 50}, {0, 1000, 0}};
  unsigned seed = 1;
  auto noise = [&seed, noise_mm] { seed = seed * 1103515245u + 12345u; return noise_mm * ((seed >> 16) % 2001 / 1000.0 - 1); };
  for (int e = 0; e < 4; ++e) {
    const double len = (v[e + 1] - v[e]).norm();
    for (int i = 0; i < static_cast<int>(len); ++i) {
      const Vec3 p = v[e] + (v[e + 1] - v[e]) * (i / len);
      out.push_back({double(out.size()), {p.x() + noise(), p.y(), p.z() + noise(), 0, 90, 0}});
    }
  }
  out.push_back({double(out.size()), {0, 1000, 0, 0, 90, 0}});
  return out;
}

TEST(PathGeometry, FindsTheCornersOfANoisySquareAndNothingElse) {
  const PathGeometry g(square_path(0.02));
  const auto c = g.corners(20);
  ASSERT_EQ(c.size(), 3u);  // the start/end vertex is no interior corner
  const double expected[] = {100, 150, 250};
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(c[i], expected[i], 1.0) << i;
  const PathGeometry line(line_path({0, 1000, 0}, {100, 1000, 0}, 100));
  EXPECT_TRUE(line.corners(20).empty());
}

TEST(StopProfile, StopsAtEveryCornerSoTheVelocityVectorStaysWithinTheAcceleration) {
  const PathGeometry g(square_path(0));  // exact sides: a noisy polyline kinks at every sample
  const double dt = 0.028, a = 40;
  for (double v : {15.0, 60.0}) {
    const StopProfile prof(g.length_mm(), g.corners(20), v, a);
    EXPECT_EQ(prof.stops(), 3u);
    Vec3 prev_p = g.at(0).translation(), prev_vel = Vec3::Zero();
    double max_accel = 0;
    const int steps = static_cast<int>(std::ceil(prof.duration_s() / dt)) + 2;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 p = g.at(prof.s_at(k * dt)).translation(), vel = (p - prev_p) / dt;
      ASSERT_LE(vel.norm(), v + 1e-6) << k;
      max_accel = std::max(max_accel, (vel - prev_vel).norm() / dt);
      prev_p = p, prev_vel = vel;
    }
    // Finite differences of positions: a within the sampling error of the ramps' ends.
    EXPECT_LT(max_accel, 1.05 * a) << v;
    EXPECT_NEAR(prof.s_at(prof.duration_s() + 1), g.length_mm(), 1e-9);
    // Without the stops the corner alone is a jump of the whole speed within one period.
    const TrapezoidProfile plain(g.length_mm(), v, a);
    double plain_max = 0;
    prev_p = g.at(0).translation(), prev_vel = Vec3::Zero();
    for (int k = 1; k <= static_cast<int>(std::ceil(plain.duration_s() / dt)) + 2; ++k) {
      const Vec3 p = g.at(plain.s_at(k * dt)).translation(), vel = (p - prev_p) / dt;
      plain_max = std::max(plain_max, (vel - prev_vel).norm() / dt);
      prev_p = p, prev_vel = vel;
    }
    EXPECT_GT(plain_max, 10 * a) << v;
  }
}

TEST(PathGeometry, InterpolatesByArcLength) {
  const PathGeometry g(line_path({0, 1000, 0}, {100, 1000, 0}, 4));
  EXPECT_NEAR(g.length_mm(), 100, 1e-9);
  EXPECT_NEAR(g.at(37).translation().x(), 37, 1e-9);
}

// A planar "arm" whose joints are the flange position (x, y, z in mm as "rad"), reachable inside a
// sphere of 1000 mm about the origin, with the limit margin the distance to that sphere and the
// manipulability 1 - (r / 1000)^2: enough to check what the dry run does with what the arm says.
class SphereArm final : public ArmKinematics {
 public:
  int joint_count() const override { return 3; }
  Pose forward(const JointVector& q) const override {
    Pose p = Pose::Identity();
    p.translation() = q;
    return p;
  }
  std::optional<JointVector> inverse(const Pose& wTf, const JointVector&) const override {
    if (wTf.translation().norm() > 1000) return std::nullopt;
    return JointVector(wTf.translation());
  }
  double limit_margin_rad(const JointVector& q) const override { return (1000 - q.norm()) / 1000; }
  double manipulability(const JointVector& q) const override { return 1 - q.squaredNorm() / 1e6; }
};

TEST(DryRun, NamesTheFirstSampleOutOfReach) {
  auto samples = line_path({200, 700, 0}, {300, 700, 0}, 10);
  samples[7].X_WP.y_mm = 3000;
  const PathGeometry g(samples);
  ReachLimits samples_only;
  samples_only.step_mm = 0;
  samples_only.joint_margin_deg = 0;
  samples_only.min_manipulability = 0;
  std::vector<ArmKinematics::JointVector> q;
  const auto f = dry_run(g, Pose::Identity(), SphereArm(), Eigen::Vector3d::Zero(), samples_only, &q);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->index, 7u);
  EXPECT_NE(f->reason.find("no inverse kinematics"), std::string::npos) << describe(*f);
}

TEST(DryRun, RefusesNearTheWorkspaceBoundaryByManipulability) {
  const PathGeometry g(line_path({0, 0, 0}, {990, 0, 0}, 9));
  ReachLimits limits;
  limits.joint_margin_deg = 0;
  limits.min_manipulability = 0.1;  // r > 949 mm
  const auto f = dry_run(g, Pose::Identity(), SphereArm(), Eigen::Vector3d::Zero(), limits);
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->reason.find("manipulability"), std::string::npos) << describe(*f);
  EXPECT_NEAR(f->X_WT.x_mm, 950, 10.0 + 1e-9);  // the first pose past 949 mm, checked every 10 mm
}

TEST(DryRun, RefusesANonFinitePose) {
  auto samples = line_path({0, 0, 0}, {100, 0, 0}, 4);
  samples[2].X_WP.z_mm = std::nan("");
  const PathGeometry g(samples);
  const auto f = dry_run(g, Pose::Identity(), SphereArm(), Eigen::Vector3d::Zero(), {});
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->reason.find("not a finite pose"), std::string::npos) << describe(*f);
}
