#include <humanpt/path/path.hpp>

#include "synthetic.hpp"

#include <gtest/gtest.h>

using namespace humanpt;
using namespace humanpt::path;
using namespace humanpt::path::test;

namespace {

constexpr double kCornerTolMm = 1.0;  // the target: corner error < 1 mm

// Largest distance of a segment breakpoint (first sample of each segment, and the last sample) from the
// matching true vertex; requires one segment per polyline edge.
double max_corner_error_mm(const CleanResult& r, const std::vector<Vec3>& v) {
  double worst = 0;
  for (std::size_t k = 0; k < r.segments.size(); ++k)
    worst = std::max(worst, (r.path[r.segments[k].first].p_mm - v[k]).norm());
  return std::max(worst, (r.path.back().p_mm - v.back()).norm());
}

TEST(CleanPath, NoisyTrapeziumWithOutliersGivesFourLinesWithSharpCorners) {
  RawPath raw = sample_polyline(trapezium_vertices(), 2.0, 0.05, 1);
  raw.p_mm[100] += Vec3(0, 5, 0);   // on the bottom edge
  raw.p_mm[300] += Vec3(0, 0, -4);  // on the top edge
  const CleanResult r = clean_path(raw);
  EXPECT_EQ(r.outliers, (std::vector<int>{100, 300}));
  ASSERT_EQ(r.segments.size(), 4u);
  for (const auto& s : r.segments) {
    EXPECT_EQ(s.kind, SegmentKind::kLine);
    EXPECT_LT(s.max_error_mm, 0.5);
  }
  const double err = max_corner_error_mm(r, trapezium_vertices());
  EXPECT_LT(err, kCornerTolMm);
  RecordProperty("corner_error_mm", std::to_string(err));
  std::printf("synthetic trapezium: max corner error %.3f mm, segment fit errors %.3f %.3f %.3f %.3f mm\n", err,
              r.segments[0].max_error_mm, r.segments[1].max_error_mm, r.segments[2].max_error_mm,
              r.segments[3].max_error_mm);
}

TEST(CleanPath, RecordedLikeTrapeziumGivesFourLinesWithSharpCorners) {
  const RawPath raw = recorded_like_trapezium(7);
  const CleanResult r = clean_path(raw);
  EXPECT_TRUE(r.outliers.empty());
  ASSERT_EQ(r.segments.size(), 4u);
  for (const auto& s : r.segments) EXPECT_EQ(s.kind, SegmentKind::kLine);
  const double err = max_corner_error_mm(r, trapezium_vertices());
  EXPECT_LT(err, kCornerTolMm);
  std::printf("recorded-like trapezium (%zu samples): max corner error %.3f mm\n", raw.p_mm.size(), err);
}

TEST(CleanPath, ResamplingIsUniformWithinOnePercent) {
  const RawPath raw = sample_arc(Vec3(100, 1300, 400), Vec3::UnitX(), Vec3::UnitZ(), 150, 100, 3.0, 0.05, 3);
  CleanOptions o;
  o.spacing_mm = 2.0;
  const CleanResult r = clean_path(raw, o);
  ASSERT_GT(r.path.size(), 10u);
  double lo = HUGE_VAL, hi = 0;
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const double d = (r.path[i].p_mm - r.path[i - 1].p_mm).norm();
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_LT((hi - lo) / hi, 0.01);
  EXPECT_LE(hi, o.spacing_mm * 1.0001);
  EXPECT_GT(lo, o.spacing_mm * 0.95);
}

TEST(CleanPath, CornersFallOnSamplesSoEachPieceIsUniform) {
  const CleanResult r = clean_path(sample_polyline(trapezium_vertices(), 2.0, 0.05, 5));
  for (const auto& s : r.segments) {
    const int n = s.last - s.first;
    const double step = (s.s_end_mm - s.s_start_mm) / n;
    EXPECT_LE(step, 2.0 + 1e-9);
    for (int i = s.first + 1; i <= s.last; ++i) EXPECT_NEAR(r.path[i].s_mm - r.path[i - 1].s_mm, step, 0.01 * step);
  }
}

TEST(CleanPath, TooFewOrNonFinitePointsAreRejected) {
  RawPath raw = sample_polyline({{0, 0, 0}, {6, 0, 0}}, 2.0, 0.0, 1);
  raw.p_mm.resize(4);
  raw.q.resize(4);
  EXPECT_THROW(clean_path(raw), std::invalid_argument);
  RawPath nan = sample_polyline({{0, 0, 0}, {20, 0, 0}}, 2.0, 0.0, 1);
  nan.p_mm[3].y() = std::nan("");
  EXPECT_THROW(clean_path(nan), std::invalid_argument);
}

// A negative or NaN option made the moving average divide by zero: -nan in every later file.
TEST(CleanPath, OptionsOutsideTheirRangeAreRejectedByName) {
  const RawPath raw = sample_polyline({{0, 0, 0}, {40, 0, 0}}, 2.0, 0.0, 1);
  auto message = [&](const CleanOptions& o) {
    try {
      clean_path(raw, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CleanOptions o;
  o.smooth_half_width_mm = -1;
  EXPECT_EQ(message(o), "clean_path: smooth_half_width_mm: expected a number in [0, 10000], got -1");
  o = {};
  o.corner_angle_deg = std::nan("");
  EXPECT_EQ(message(o), "clean_path: corner_angle_deg: expected a number in (0, 180], got nan");
  o = {};
  o.outlier_half_window = 0;
  EXPECT_EQ(message(o), "clean_path: outlier_half_window: expected a number in [1, 1000], got 0");
  o = {};
  o.smooth_half_width_mm = 0;  // no smoothing is allowed
  EXPECT_EQ(message(o), "");
}

TEST(Orientation, SmoothingConstantOrientationReducesSpreadAndKeepsMean) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, deg2rad(0.5));
  const Quat q0 = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  std::vector<double> s;
  std::vector<Quat> q;
  for (int i = 0; i < 400; ++i) {
    s.push_back(i * 1.0);
    q.push_back(q0 * Quat(Eigen::AngleAxisd(Vec3(noise(rng), noise(rng), noise(rng)).norm(),
                                            Vec3(noise(rng), noise(rng), noise(rng)).normalized())));
  }
  auto spread_deg = [&](const std::vector<Quat>& v) {
    double sum = 0;
    for (const auto& x : v) sum += rad2deg(x.angularDistance(q0));
    return sum / double(v.size());
  };
  const std::vector<Quat> smooth = smooth_orientations(s, q, s, 10.0);
  EXPECT_LT(spread_deg(smooth), 0.4 * spread_deg(q));
  // The mean is kept: smoothing moves it by far less than the noise of the raw mean itself.
  const std::vector<double> ones(q.size(), 1.0);
  const Quat raw_mean = mean_quaternion(q, ones), smooth_mean = mean_quaternion(smooth, ones);
  EXPECT_LT(rad2deg(smooth_mean.angularDistance(raw_mean)), 0.01);
  EXPECT_LT(rad2deg(raw_mean.angularDistance(q0)), 0.1);
}

TEST(Orientation, MeanHandlesTheDoubleCover) {
  const Quat a(Eigen::AngleAxisd(0.2, Vec3::UnitZ())), b(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  const Quat neg_b(-b.w(), -b.x(), -b.y(), -b.z());
  const Quat m = mean_quaternion({a, neg_b}, {1.0, 1.0});
  EXPECT_NEAR(rad2deg(m.angularDistance(Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ())))), 0.0, 1e-6);
}

}  // namespace
