// The teach loop's supervisor without the loop: what it commands for a full pose, a partial view and a
// loss, against the servo's own answers for the same inputs and against the geometry of the layout.
#include <humanpt/supervisor.hpp>
#include <humanpt/tob_layout.hpp>

#include <gtest/gtest.h>

using namespace humanpt;

namespace {

const TobLayout kLayout{};

Pose tob_at(double x, double y, double z, double yaw_deg) {
  return from_state({x, y, z, yaw_deg, 4, -3});
}

// The detection of a TOB at cTg with only the given sources visible (labels known or not).
Detection seen(const Pose& cTg, std::initializer_list<SourceLabel> visible, bool labelled = true) {
  const auto g = kLayout.sources_in_g();
  Detection d;
  for (SourceLabel l : visible) {
    SourcePair p;
    p.label = labelled ? l : SourceLabel::Unknown;
    p.point_mm = cTg * g[static_cast<std::size_t>(l)];
    d.pairs.push_back(p);
  }
  return d;
}

PoseResult pose_of(const Pose& cTg) {
  PoseResult r;
  r.ok = true;
  r.cTg = cTg;
  return r;
}

bool same(const FlangeTwist& a, const FlangeTwist& b) {
  return (a.v_mm_s - b.v_mm_s).norm() < 1e-12 && (a.w_rad_s - b.w_rad_s).norm() < 1e-12;
}

struct Fixture : ::testing::Test {
  ServoParams params;
  Pose fTc = from_state({0, 0, 120, 0, 0, 0});
  PoseServo servo{params, fTc}, reference{params, fTc};
  TrackingSupervisor sup{servo, kLayout.sources_in_g()};
  Pose wTf = from_state({800, 300, 500, 10, 80, 0});
};

}  // namespace

TEST_F(Fixture, FullPoseIsSixDofTracking) {
  const Pose cTg = tob_at(12, -7, 640, 8);
  const FlangeTwist fV = sup.step(seen(cTg, {SourceLabel::A, SourceLabel::B, SourceLabel::C}), pose_of(cTg), wTf);
  EXPECT_EQ(sup.last(), Tracking::Full);
  EXPECT_TRUE(same(fV, reference.track(cTg)));
  EXPECT_EQ(sup.counts().full_cycles, 1u);
}

TEST_F(Fixture, PartialViewPlacesGFromTheLabelledSourcesAndTheLastOrientation) {
  const Pose cTg = tob_at(12, -7, 640, 8);
  sup.step(seen(cTg, {SourceLabel::A, SourceLabel::B, SourceLabel::C}), pose_of(cTg), wTf);
  // Source C hidden: A and B with the last full pose's rotation point exactly at G.
  const FlangeTwist fV = sup.step(seen(cTg, {SourceLabel::A, SourceLabel::B}), PoseResult{}, wTf);
  EXPECT_EQ(sup.last(), Tracking::Partial);
  ASSERT_TRUE(sup.partial_target_c().has_value());
  EXPECT_LT((*sup.partial_target_c() - cTg.translation()).norm(), 1e-9);
  reference.track(cTg);
  EXPECT_TRUE(same(fV, reference.track_position(cTg.translation())));
  EXPECT_EQ(sup.counts().partial_cycles, 1u);
  EXPECT_EQ(sup.counts().lost_events, 0u);
}

TEST_F(Fixture, PartialViewWithoutAPoseTakesTheMeanOfTheVisibleSources) {
  const Pose cTg = tob_at(0, 0, 600, 0);
  const Detection d = seen(cTg, {SourceLabel::A, SourceLabel::C}, false);
  sup.step(d, PoseResult{}, wTf);
  ASSERT_TRUE(sup.partial_target_c().has_value());
  EXPECT_LT((*sup.partial_target_c() - (d.pairs[0].point_mm + d.pairs[1].point_mm) / 2).norm(), 1e-12);
}

TEST_F(Fixture, LossStopsOnTheCurrentLocationAndCountsOneEventPerLoss) {
  const Pose cTg = tob_at(0, 0, 600, 0);
  sup.step(seen(cTg, {SourceLabel::A, SourceLabel::B, SourceLabel::C}), pose_of(cTg), wTf);
  for (int k = 0; k < 5; ++k) {
    const FlangeTwist fV = sup.step(Detection{}, PoseResult{}, wTf);
    EXPECT_EQ(fV.v_mm_s.norm() + fV.w_rad_s.norm(), 0.0);
    EXPECT_EQ(sup.last(), Tracking::Lost);
  }
  sup.step(seen(cTg, {SourceLabel::A, SourceLabel::B, SourceLabel::C}), pose_of(cTg), wTf);
  sup.step(Detection{}, PoseResult{}, wTf);
  EXPECT_EQ(sup.counts().lost_cycles, 6u);
  EXPECT_EQ(sup.counts().lost_events, 2u);
}

TEST_F(Fixture, LossReturnsToTheInitialLocationWhenAskedTo) {
  sup.set_loss_behaviour(LossBehaviour::ReturnToInitialLocation);
  const FlangeTwist none = sup.step(Detection{}, PoseResult{}, wTf);  // no initial location yet: stop
  EXPECT_EQ(sup.last(), Tracking::Lost);
  EXPECT_EQ(none.v_mm_s.norm(), 0.0);
  const Pose home = from_state({850, 300, 500, 10, 80, 0});
  sup.set_initial_location(home);
  const FlangeTwist fV = sup.step(Detection{}, PoseResult{}, wTf);
  EXPECT_EQ(sup.last(), Tracking::Returning);
  EXPECT_TRUE(same(fV, reference.move_to(wTf, home)));
  EXPECT_GT(fV.v_mm_s.norm(), 1.0);
  EXPECT_EQ(sup.counts().returning_cycles, 1u);
}

TEST_F(Fixture, WithoutPositionOnlyAPartialViewIsALoss) {
  sup.set_position_only(false);
  const FlangeTwist fV = sup.step(seen(tob_at(0, 0, 600, 0), {SourceLabel::A}), PoseResult{}, wTf);
  EXPECT_EQ(sup.last(), Tracking::Lost);
  EXPECT_EQ(fV.v_mm_s.norm(), 0.0);
}
