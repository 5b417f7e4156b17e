// The operator's live controls and the latest-snapshot slot, without Qt and without the loop.
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/live_view.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace humanpt {
namespace {

using Clock = LiveControls::Clock;
constexpr double kMaxV = 100, kMaxW = 60 * M_PI / 180;  // the paper's controller

FlangeTwist twist(double vx, double vy, double vz, double wx, double wy, double wz) {
  FlangeTwist t;
  t.v_mm_s = Vec3(vx, vy, vz);
  t.w_rad_s = Vec3(wx, wy, wz);
  return t;
}

TEST(LiveControls, SpeedScaleIsClampedToZeroOne) {
  LiveControls c;
  c.set_speed_scale(5);
  EXPECT_EQ(c.values().speed_scale, 1);
  c.set_speed_scale(-2);
  EXPECT_EQ(c.values().speed_scale, 0);
  c.set_speed_scale(NAN);
  EXPECT_EQ(c.values().speed_scale, 0);
  c.set_speed_scale(0.4);
  EXPECT_DOUBLE_EQ(c.values().speed_scale, 0.4);
}

TEST(LiveControls, RefusesValuesOutOfRange) {
  LiveControls c;
  EXPECT_FALSE(c.set_dz_mm(-1));
  EXPECT_FALSE(c.set_dz_mm(NAN));
  EXPECT_FALSE(c.set_dz_mm(INFINITY));
  EXPECT_FALSE(c.values().dz_mm.has_value());
  EXPECT_TRUE(c.set_dz_mm(450));
  EXPECT_EQ(*c.values().dz_mm, 450);
  EXPECT_FALSE(c.set_record_every(0));
  EXPECT_TRUE(c.set_record_every(3));
  EXPECT_EQ(*c.values().record_every, 3);
  SegmentationSettings s;
  s.threshold = 300;
  EXPECT_FALSE(c.set_segmentation(s));
  EXPECT_EQ(c.values().segmentation_serial, 0u);
  s.threshold = 90;
  EXPECT_TRUE(c.set_segmentation(s));
  EXPECT_EQ(c.values().segmentation_serial, 1u);
  EXPECT_EQ(c.values().segmentation->threshold, 90);
}

// Whatever the window sets (any scale, even one written straight into Values; any servo command;
// any jog), the loop's command stays within the configured maxima.
TEST(LiveCommand, NeverExceedsTheConfiguredMaxima) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> big(-1e4, 1e4), scale(-3, 3), unit(0, 1);
  const Pose wTf = Pose(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  for (int i = 0; i < 20000; ++i) {
    LiveControls::Values v;
    v.speed_scale = i % 50 == 0 ? NAN : scale(rng);
    v.servo_paused = unit(rng) < 0.5;
    LiveControls::Jog jog;
    jog.active = unit(rng) < 0.7;
    jog.frame = unit(rng) < 0.5 ? JogFrame::World : JogFrame::Tool;
    jog.twist = twist(big(rng), big(rng), big(rng), big(rng), big(rng), big(rng));
    const FlangeTwist cmd = twist(big(rng), big(rng), big(rng), big(rng), big(rng), big(rng));
    const FlangeTwist out = live_command(cmd, v, jog, wTf, kMaxV, kMaxW);
    ASSERT_TRUE(out.v_mm_s.allFinite() && out.w_rad_s.allFinite());
    const double s = std::isnan(v.speed_scale) ? 0 : std::clamp(v.speed_scale, 0.0, 1.0);
    const double frac = v.servo_paused ? kJogSpeedFraction : 1.0;
    ASSERT_LE(out.v_mm_s.norm(), kMaxV * s * frac * (1 + 1e-12)) << i;
    ASSERT_LE(out.w_rad_s.norm(), kMaxW * s * frac * (1 + 1e-12)) << i;
  }
}

TEST(LiveCommand, ScaleKeepsTheDirectionOfTheServoCommand) {
  LiveControls::Values v;
  v.speed_scale = 0.5;
  const FlangeTwist out = live_command(twist(300, 400, 0, 0, 0, 2), v, {}, Pose::Identity(), kMaxV, kMaxW);
  EXPECT_NEAR(out.v_mm_s.x(), 30, 1e-9);  // 500 mm/s scaled to 50 along (0.6, 0.8, 0)
  EXPECT_NEAR(out.v_mm_s.y(), 40, 1e-9);
  EXPECT_NEAR(out.w_rad_s.z(), 0.5 * kMaxW, 1e-12);
  // A command within the limits passes unchanged.
  const FlangeTwist small = live_command(twist(1, 2, 3, 0.01, 0, 0), v, {}, Pose::Identity(), kMaxV, kMaxW);
  EXPECT_NEAR((small.v_mm_s - Vec3(1, 2, 3)).norm(), 0, 1e-12);
}

TEST(LiveCommand, PausedHoldsTheArmAndNonFiniteGivesZero) {
  LiveControls::Values v;
  v.servo_paused = true;
  const FlangeTwist held = live_command(twist(50, 0, 0, 0, 0, 0), v, {}, Pose::Identity(), kMaxV, kMaxW);
  EXPECT_EQ(held.v_mm_s.norm() + held.w_rad_s.norm(), 0);
  v.servo_paused = false;
  const FlangeTwist bad = live_command(twist(NAN, 0, 0, 0, 0, 0), v, {}, Pose::Identity(), kMaxV, kMaxW);
  EXPECT_EQ(bad.v_mm_s.norm() + bad.w_rad_s.norm(), 0);
}

TEST(LiveCommand, WorldJogIsTurnedIntoTheFlangeFrame) {
  LiveControls::Values v;
  v.servo_paused = true;
  LiveControls::Jog jog;
  jog.active = true;
  jog.frame = JogFrame::World;
  jog.twist = twist(10, 0, 0, 0, 0, 0.1);  // within 25% of the limits: not scaled
  const Pose wTf(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()) * Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  const FlangeTwist f = live_command({}, v, jog, wTf, kMaxV, kMaxW);
  // Back in W, the flange-frame twist is the world twist the operator asked for.
  EXPECT_NEAR((wTf.linear() * f.v_mm_s - Vec3(10, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((wTf.linear() * f.w_rad_s - Vec3(0, 0, 0.1)).norm(), 0, 1e-12);
  jog.frame = JogFrame::Tool;
  const FlangeTwist t = live_command({}, v, jog, wTf, kMaxV, kMaxW);
  EXPECT_NEAR((t.v_mm_s - Vec3(10, 0, 0)).norm(), 0, 1e-12);
}

TEST(LiveControls, JogNeedsThePauseAndDiesWithoutRefresh) {
  LiveControls c;
  const auto t0 = Clock::now();
  ASSERT_TRUE(c.jog(Vec3(5, 0, 0), Vec3::Zero(), JogFrame::Tool, t0));
  EXPECT_FALSE(c.jog_at(t0).active) << "the servo runs: a jog must not fight it";
  c.set_servo_paused(true);
  ASSERT_TRUE(c.jog(Vec3(5, 0, 0), Vec3::Zero(), JogFrame::Tool, t0));
  EXPECT_TRUE(c.jog_at(t0 + std::chrono::milliseconds(200)).active);
  EXPECT_FALSE(c.jog_at(t0 + std::chrono::milliseconds(300)).active) << "dead man: a stalled window stops the jog";
  ASSERT_TRUE(c.jog(Vec3(5, 0, 0), Vec3::Zero(), JogFrame::Tool, t0 + std::chrono::milliseconds(250)));
  EXPECT_TRUE(c.jog_at(t0 + std::chrono::milliseconds(300)).active) << "a refreshed jog goes on";
  c.stop_jog();
  EXPECT_FALSE(c.jog_at(t0 + std::chrono::milliseconds(300)).active);
  ASSERT_TRUE(c.jog(Vec3(5, 0, 0), Vec3::Zero(), JogFrame::Tool, t0));
  EXPECT_FALSE(c.jog(Vec3(NAN, 0, 0), Vec3::Zero(), JogFrame::Tool, t0));
  EXPECT_FALSE(c.jog_at(t0).active) << "a non-finite jog stops the one in progress";
  ASSERT_TRUE(c.jog(Vec3(5, 0, 0), Vec3::Zero(), JogFrame::Tool, t0));
  c.set_servo_paused(false);
  c.set_servo_paused(true);
  EXPECT_FALSE(c.jog_at(t0).active) << "resuming the servo ends the jog";
}

TEST(LiveControls, StopIsSticky) {
  LiveControls c;
  EXPECT_FALSE(c.stop_requested());
  EXPECT_FALSE(c.commands_sent_at_stop().has_value());
  c.note_command_sent(), c.note_command_sent(), c.note_command_sent();
  c.request_stop();
  EXPECT_TRUE(c.stop_requested());
  c.note_command_sent();  // the command under way when the stop came
  c.request_stop();       // a second press: the first one's count stays
  EXPECT_EQ(c.commands_sent_at_stop(), std::optional<std::uint64_t>(3));
  EXPECT_EQ(c.commands_sent(), 4u);
}

TEST(SnapshotSlot, KeepsOnlyTheLatestAndAsksOnlyWhenTaken) {
  SnapshotSlot slot;
  EXPECT_TRUE(slot.wanted());
  EXPECT_EQ(slot.take(), nullptr);
  auto a = std::make_shared<LiveSnapshot>();
  a->r.cycle = 1;
  slot.publish(a);
  EXPECT_FALSE(slot.wanted());
  auto b = std::make_shared<LiveSnapshot>();
  b->r.cycle = 2;
  slot.publish(b);  // the window was slow: cycle 1 is dropped
  auto got = slot.take();
  ASSERT_NE(got, nullptr);
  EXPECT_EQ(got->r.cycle, 2u);
  EXPECT_EQ(slot.take(), nullptr);
  EXPECT_TRUE(slot.wanted());
  EXPECT_EQ(slot.published(), 2u);
}

TEST(SnapshotSlot, HistoryIsBounded) {
  SnapshotSlot slot;
  CycleReadout r;
  for (std::size_t i = 0; i < SnapshotSlot::history_max + 10; ++i) r.cycle = i, slot.add_point(r);
  const auto pts = slot.drain_points();
  ASSERT_EQ(pts.size(), SnapshotSlot::history_max);
  EXPECT_EQ(pts.front().cycle, 10u);
  EXPECT_TRUE(slot.drain_points().empty());
}

}  // namespace
}  // namespace humanpt
