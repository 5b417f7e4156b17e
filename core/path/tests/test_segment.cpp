#include <humanpt/path/path.hpp>

#include "synthetic.hpp"

#include <gtest/gtest.h>

using namespace humanpt;
using namespace humanpt::path;
using namespace humanpt::path::test;

namespace {

TEST(Segmentation, NoisyArcIsOneArcWithItsRadius) {
  const Vec3 u = Vec3(1, 0, 1).normalized(), v = Vec3(0, 1, 0);
  const RawPath raw = sample_arc(Vec3(50, 1200, 300), u, v, 120, 140, 2.0, 0.05, 2);
  const CleanResult r = clean_path(raw);
  ASSERT_EQ(r.segments.size(), 1u);
  const Segment& s = r.segments[0];
  EXPECT_EQ(s.kind, SegmentKind::kArc);
  EXPECT_NEAR(s.radius_mm, 120, 0.5);
  EXPECT_LT((s.centre_mm - Vec3(50, 1200, 300)).norm(), 0.5);
  EXPECT_NEAR(std::abs(s.normal.dot(u.cross(v))), 1.0, 1e-3);
  EXPECT_NEAR(s.end_angle_deg - s.start_angle_deg, 140, 1.0);
  EXPECT_LT(s.max_error_mm, 0.5);
  std::printf("arc r 120: fitted r %.3f mm, centre error %.3f mm, max fit error %.3f mm\n", s.radius_mm,
              (s.centre_mm - Vec3(50, 1200, 300)).norm(), s.max_error_mm);
}

TEST(Segmentation, LineThenArcAreSplitAtTheJoin) {
  // A 100 mm line tangent to a 90 deg arc of radius 80: no corner, so split-and-merge finds the join.
  std::vector<PathSample> path;
  for (int i = 0; i <= 50; ++i) path.push_back({i * 2.0, Vec3(i * 2.0, 0, 0)});
  const int n_arc = 63;
  for (int i = 1; i <= n_arc; ++i) {
    const double a = (kPi / 2) * i / n_arc;
    path.push_back({100 + 80 * a, Vec3(100 + 80 * std::sin(a), 80 - 80 * std::cos(a), 0)});
  }
  const std::vector<Segment> segs = segment_path(path, 0.5);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].kind, SegmentKind::kLine);
  EXPECT_EQ(segs[1].kind, SegmentKind::kArc);
  EXPECT_NEAR(segs[1].radius_mm, 80, 0.5);
  EXPECT_NEAR(path[segs[0].last].p_mm.x(), 100, 6.0);  // the join, within a few samples
}

TEST(Segmentation, CollinearPiecesAreMerged) {
  std::vector<PathSample> path;
  for (int i = 0; i <= 100; ++i) path.push_back({i * 1.0, Vec3(i * 1.0, 0.0, 0.0)});
  const std::vector<Segment> segs = segment_path(path, 0.1, {30, 60});
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_LT(segs[0].max_error_mm, 1e-9);
  EXPECT_LT((segs[0].end_mm - Vec3(100, 0, 0)).norm(), 1e-9);
}

}  // namespace
