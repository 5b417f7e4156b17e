// Every read through remote_robot says when its state is stale (kStaleState): the served robot's flag
// passed on, a round trip longer than one period, and no reply at all (the last state, flagged).
#include "test_remote_client.hpp"
#include "test_remote_mock.hpp"

#include <gtest/gtest.h>

#include <optional>

using namespace humanpt;
using namespace humanpt::remote;
using humanpt::test::MockRobot;
using humanpt::test::ServerThread;

namespace {

// A robot whose read() takes `read_ms` and reports `flags`, with a period of `period_s`.
class SlowRobot final : public RobotInterface {
 public:
  SlowRobot(int read_ms, std::uint32_t flags, double period_s = 0.01)
      : read_ms_(read_ms), flags_(flags), period_s_(period_s) {}
  RobotStatus start() override { return RobotStatus::Ok; }
  RobotStatus read(RobotState& s) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(read_ms_));
    s.wTf = Pose::Identity();
    s.wTf.translation() = Vec3(1, 2, 3);
    s.stamp_s = ++reads_ * 0.01;
    s.flags = flags_;
    return RobotStatus::Ok;
  }
  RobotStatus command(const FlangeTwist&) override { return RobotStatus::Ok; }
  void stop() override {}
  double period_s() const override { return period_s_; }
  std::string last_error() const override { return ""; }

 private:
  int read_ms_;
  std::uint32_t flags_;
  double period_s_;
  int reads_ = 0;
};

}  // namespace

TEST(RemoteStale, AFreshStateIsNotFlaggedAndTheServedRobotsFlagIsPassedOn) {
  // A 200 ms period: a loopback round trip (~0.1 ms) stays far below it even on a loaded machine.
  SlowRobot fresh(0, 0, 0.2), stale(0, kStaleState | kNearSingularity, 0.2);
  {
    ServerThread st(fresh, test::loopback_params());
    RemoteRobot client(test::client_params(st.endpoint()));
    ASSERT_EQ(client.start(), RobotStatus::Ok);  // the period comes from the server
    RobotState s;
    int flagged = 0;
    for (int k = 0; k < 20; ++k) {
      ASSERT_EQ(client.read(s), RobotStatus::Ok);
      flagged += (s.flags & kStaleState) != 0;
    }
    EXPECT_EQ(flagged, 0);
  }
  ServerThread st(stale, test::loopback_params());
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  RobotState s;
  ASSERT_EQ(client.read(s), RobotStatus::Ok);
  EXPECT_EQ(s.flags, kStaleState | kNearSingularity);
}

TEST(RemoteStale, ARoundTripLongerThanAPeriodIsFlagged) {
  SlowRobot slow(30, 0);  // 30 ms per read, period 10 ms
  ServerThread st(slow, test::loopback_params());
  RemoteRobot client(test::client_params(st.endpoint()));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  RobotState s;
  ASSERT_EQ(client.read(s), RobotStatus::Ok);
  EXPECT_TRUE(s.flags & kStaleState);
  EXPECT_EQ(s.wTf.translation(), Vec3(1, 2, 3));  // the state itself is the robot's
}

TEST(RemoteStale, NoReplyGivesTheLastStateFlaggedAndFault) {
  MockRobot robot(0.01);
  std::optional<ServerThread> st;
  st.emplace(robot, test::loopback_params());
  RemoteRobot client(test::client_params(st->endpoint(), 200));
  ASSERT_EQ(client.start(), RobotStatus::Ok);
  FlangeTwist fV;
  fV.v_mm_s = Vec3(100, 0, 0);
  ASSERT_EQ(client.command(fV), RobotStatus::Ok);  // the mock moves 1 mm
  RobotState good;
  ASSERT_EQ(client.read(good), RobotStatus::Ok);
  EXPECT_FALSE(good.flags & kStaleState);
  EXPECT_NEAR(good.wTf.translation().x(), 1.0, 1e-12);
  st.reset();  // the server is gone
  RobotState s;  // a fresh object: read() fills it with the last state received
  EXPECT_EQ(client.read(s), RobotStatus::Fault);
  EXPECT_TRUE(s.flags & kStaleState);
  EXPECT_TRUE(s.wTf.isApprox(good.wTf, 0));
  EXPECT_EQ(s.stamp_s, good.stamp_s);
}
