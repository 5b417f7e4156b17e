#include <humanpt/report/error_stats.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace humanpt;
using namespace humanpt::report;

namespace {
constexpr double kTol = 1e-12;
StateVector sv(double x, double yaw = 0) { return {x, 0, 0, yaw, 0, 0}; }
}  // namespace

TEST(ErrorStats, MatchesHandComputedValues) {
  // x errors 1, -1, 3: ME 1, MAE 5/3, MaxE 3, sample SD sqrt((0 + 4 + 4) / 2) = 2.
  const auto t = compute_errors({sv(11), sv(9), sv(13)}, {sv(10), sv(10), sv(10)});
  EXPECT_EQ(t.samples, 3u);
  EXPECT_NEAR(t.me[0], 1.0, kTol);
  EXPECT_NEAR(t.mae[0], 5.0 / 3.0, kTol);
  EXPECT_NEAR(t.max_e[0], 3.0, kTol);
  EXPECT_NEAR(t.sd[0], 2.0, kTol);
  EXPECT_NEAR(t.mae[1], 0.0, kTol);
}

TEST(ErrorStats, AngleErrorsWrapAcross180) {
  // 179 vs -179 is 2 deg apart, not 358.
  const auto t = compute_errors({sv(0, 179), sv(0, -179)}, {sv(0, -179), sv(0, 179)});
  EXPECT_NEAR(t.mae[3], 2.0, kTol);
  EXPECT_NEAR(t.max_e[3], 2.0, kTol);
  EXPECT_NEAR(t.me[3], 0.0, kTol);  // -2 and +2
}

TEST(ErrorStats, WrapAngleIsHalfOpenAt180) {
  EXPECT_DOUBLE_EQ(wrap_angle_deg(180), -180);
  EXPECT_DOUBLE_EQ(wrap_angle_deg(-180), -180);
  EXPECT_DOUBLE_EQ(wrap_angle_deg(358), -2);
  EXPECT_DOUBLE_EQ(wrap_angle_deg(-190), 170);
  EXPECT_DOUBLE_EQ(wrap_angle_deg(725), 5);
}

TEST(ErrorStats, SizeMismatchOrNoSamplesThrow) {
  EXPECT_THROW(compute_errors({sv(1)}, {}), std::invalid_argument);
  EXPECT_THROW(compute_errors({}, {}), std::invalid_argument);
}

TEST(ErrorStats, RowsWithoutMeasurementOrTruthAreSkipped) {
  std::vector<RecordRow> rows(3);
  rows[0].X_WG = sv(2);
  rows[0].true_X_WG = sv(1);
  rows[1].true_X_WG = sv(1);  // lost
  rows[2].X_WG = sv(5);       // no truth
  const auto t = compute_errors(rows);
  EXPECT_EQ(t.samples, 1u);
  EXPECT_NEAR(t.me[0], 1.0, kTol);
  EXPECT_THROW(compute_errors(rows, /*tip=*/true), std::invalid_argument);
}

TEST(PathDeviation, CircleDistancesMatchGeometry) {
  const Vec3 c(147.5, 1378.5, 448.0);
  const Vec3 n(0, 0, 2);  // any length
  const double r = 246;
  EXPECT_NEAR(distance_to_circle(c + Vec3(r, 0, 0), c, n, r), 0, 1e-9);
  EXPECT_NEAR(distance_to_circle(c, c, n, r), r, 1e-9);
  EXPECT_NEAR(distance_to_circle(c + Vec3(0, 0, 10), c, n, r), std::hypot(10, r), 1e-9);
  EXPECT_NEAR(distance_to_circle(c + Vec3(0, 2 * r, 0), c, n, r), r, 1e-9);
  EXPECT_NEAR(distance_to_circle(c + Vec3(0, -(r + 3), 4), c, n, r), 5, 1e-9);
}

TEST(PathDeviation, TiltedCircle) {
  // Circle of radius 1 in the plane x = z (normal (1, 0, -1)); (0, 1, 0) lies on it.
  const Vec3 n(1, 0, -1);
  EXPECT_NEAR(distance_to_circle({0, 1, 0}, Vec3::Zero(), n, 1), 0, 1e-12);
  EXPECT_NEAR(distance_to_circle(Vec3(0, 1, 0) + 0.5 * n.normalized(), Vec3::Zero(), n, 1), 0.5, 1e-12);
  EXPECT_THROW(distance_to_circle({0, 0, 0}, Vec3::Zero(), Vec3::Zero(), 1), std::invalid_argument);
}

TEST(PathDeviation, PolylineOpenAndClosed) {
  const std::vector<Vec3> square = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
  EXPECT_NEAR(distance_to_polyline({5, -3, 0}, square, false), 3, 1e-12);
  EXPECT_NEAR(distance_to_polyline({5, 5, 4}, square, true), std::hypot(5, 4), 1e-12);
  // Near the closing edge (0,10)-(0,0): only the closed polyline has it.
  EXPECT_NEAR(distance_to_polyline({-1, 5, 0}, square, true), 1, 1e-12);
  EXPECT_NEAR(distance_to_polyline({-1, 5, 0}, square, false), std::hypot(1, 5), 1e-12);
  // Beyond an end: distance to the end vertex.
  EXPECT_NEAR(distance_to_polyline({13, -4, 0}, square, false), 5, 1e-12);
}

TEST(PathDeviation, PolylineDegenerateCases) {
  EXPECT_NEAR(distance_to_polyline({3, 4, 0}, {Vec3::Zero()}, false), 5, 1e-12);
  EXPECT_THROW(distance_to_polyline({0, 0, 0}, {}, true), std::invalid_argument);
}

TEST(PathDeviation, SummaryMeanMaxRms) {
  const auto s = summarize_distances({3, 4});
  EXPECT_DOUBLE_EQ(s.mean_mm, 3.5);
  EXPECT_DOUBLE_EQ(s.max_mm, 4);
  EXPECT_DOUBLE_EQ(s.rms_mm, std::sqrt(12.5));
  EXPECT_EQ(s.count, 2u);
  EXPECT_THROW(summarize_distances({}), std::invalid_argument);
}

TEST(ErrorStats, TipErrorsAreLabelledXWP) {
  std::vector<RecordRow> rows(1);
  rows[0].X_WP = sv(2);
  rows[0].true_X_WP = sv(1);
  EXPECT_EQ(compute_errors(rows, /*tip=*/true).state, "X_WP");
  EXPECT_EQ(compute_errors({sv(1)}, {sv(1)}).state, "X_WG");
}
