// Recording windows and the one pose mean: against the geodesic mean, and against a window computed
// by hand.
#include <humanpt/report/recording.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanpt;

namespace {
// Angle between the chordal mean (PoseMean) and the geodesic (Karcher) mean of 50 rotations spread by
// sigma about a centre, and the error of the mean translation.
std::pair<double, double> chordal_vs_geodesic(double sigma_deg) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, deg2rad(sigma_deg));
  const Pose centre = from_state({100, 200, 300, 20, -10, 5});
  PoseMean mean;
  std::vector<Vec3> r;
  for (int k = 0; k < 50; ++k) {
    r.emplace_back(n(rng), n(rng), n(rng));
    Pose p = centre;
    p.linear() = centre.linear() * rotation_from_vector(r.back());
    p.translation() += Vec3(k, -k, 2 * k);
    mean.add(p);
  }
  Mat3 g = centre.linear();  // fixed-point iteration in the tangent space
  for (int it = 0; it < 50; ++it) {
    Vec3 step = Vec3::Zero();
    for (const auto& v : r) {
      const Eigen::AngleAxisd aa(g.transpose() * centre.linear() * rotation_from_vector(v));
      step += aa.angle() * aa.axis() / static_cast<double>(r.size());
    }
    g = g * rotation_from_vector(step);
  }
  const Pose m = mean.mean();
  return {rotation_angle_deg(m.linear(), g), (m.translation() - (centre.translation() + Vec3(24.5, -24.5, 49))).norm()};
}
}  // namespace

TEST(PoseMean, EqualsTheGeodesicMeanForTheSpreadsOfARecordingWindow) {
  // A recording window or a calibration pause spreads by hundredths of a degree: the two means agree
  // far below anything measurable; at 2 deg they still agree to a few 1e-4 deg.
  const auto [window_deg, window_mm] = chordal_vs_geodesic(0.05);
  EXPECT_LT(window_deg, 1e-8);
  EXPECT_LT(window_mm, 1e-9);
  EXPECT_LT(chordal_vs_geodesic(2.0).first, 5e-4);
  EXPECT_THROW(PoseMean().mean(), std::logic_error);
}

TEST(RecordingWindow, RecordsTheMeanAtTheMeanTimeAndTheTruthOverTheSameCycles) {
  Pose gTp = Pose::Identity();
  gTp.translation() = Vec3(0, 0, 50);
  report::RecordingWindow w(true, gTp);
  SceneTruth truth;
  truth.valid = true;
  for (int k = 0; k < 4; ++k) {
    const Pose wTg = from_state({10.0 * k, 0, 0, 0, 0, 0});
    truth.wTg = from_state({10.0 * k + 1, 0, 0, 0, 0, 0});
    truth.wTp = truth.wTg * gTp;
    w.add(0.1 * k, k == 2 ? std::nullopt : std::optional<Pose>(wTg), truth);  // cycle 2 lost
  }
  const report::RecordRow row = w.take(0.3, 3, 3, "ok", truth);
  ASSERT_TRUE(row.X_WG && row.true_X_WG && row.X_WP);
  EXPECT_NEAR(row.X_WG->x_mm, (0 + 10 + 30) / 3.0, 1e-9);
  EXPECT_NEAR(row.true_X_WG->x_mm, (1 + 11 + 31) / 3.0, 1e-9);
  EXPECT_NEAR(row.t_s, (0 + 0.1 + 0.3) / 3.0, 1e-12);
  EXPECT_NEAR(row.X_WP->z_mm, 50, 1e-9);
  // The next window starts empty: a window with no measurement holds the truth only.
  const report::RecordRow lost = w.take(0.4, 4, 0, "lost", truth);
  EXPECT_FALSE(lost.X_WG);
  ASSERT_TRUE(lost.true_X_WG);
  EXPECT_NEAR(lost.true_X_WG->x_mm, 31, 1e-9);
  EXPECT_EQ(lost.t_s, 0.4);
}

TEST(RecordingWindow, WithoutAveragingRecordsTheLastCycle) {
  report::RecordingWindow w(false, std::nullopt);
  w.add(0, from_state({5, 0, 0, 0, 0, 0}), SceneTruth{});
  w.add(1, from_state({7, 0, 0, 0, 0, 0}), SceneTruth{});
  const auto row = w.take(1, 1, 3, "ok", SceneTruth{});
  ASSERT_TRUE(row.X_WG);
  EXPECT_NEAR(row.X_WG->x_mm, 7, 1e-12);
  EXPECT_FALSE(row.true_X_WG);
}
