// The stop guard (stop() exactly once on every path) and the signal scope (a signal becomes a flag,
// the previous handler comes back).
#include <humanpt/session/safety.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <stdexcept>

using namespace humanpt;

namespace {

struct CountingRobot final : RobotInterface {
  int stops = 0;
  bool throw_on_stop = false;
  RobotStatus start() override { return RobotStatus::Ok; }
  RobotStatus read(RobotState&) override { return RobotStatus::Ok; }
  RobotStatus command(const FlangeTwist&) override { return RobotStatus::Ok; }
  void stop() override {
    ++stops;
    if (throw_on_stop) throw std::runtime_error("brakes");
  }
  double period_s() const override { return 0.028; }
  std::string last_error() const override { return ""; }
};

volatile std::sig_atomic_t g_previous_handler_ran = 0;
extern "C" void previous_handler(int) { g_previous_handler_ran = 1; }

}  // namespace

TEST(RobotStopGuard, StopsOnceWhetherCalledOrDestroyed) {
  CountingRobot robot;
  {
    RobotStopGuard guard(robot);
    guard.stop();
    guard.stop();
  }
  EXPECT_EQ(robot.stops, 1);
  {
    RobotStopGuard guard(robot);
  }
  EXPECT_EQ(robot.stops, 2);
}

TEST(RobotStopGuard, StopsWhenAnExceptionLeavesTheScope) {
  CountingRobot robot;
  try {
    RobotStopGuard guard(robot);
    throw std::runtime_error("a plugin failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(robot.stops, 1);
}

TEST(RobotStopGuard, KeepsWhatAThrowingStopSaid) {
  CountingRobot robot;
  robot.throw_on_stop = true;
  RobotStopGuard guard(robot);
  EXPECT_EQ(guard.stop(), "stop() threw: brakes");
  EXPECT_TRUE(guard.stopped());
  EXPECT_EQ(robot.stops, 1);
}

TEST(SignalScope, TurnsTermIntAndHupIntoAFlagAndRestoresTheHandler) {
  std::signal(SIGTERM, previous_handler);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SignalScope scope;
    EXPECT_EQ(SignalScope::received(), 0);
    std::raise(sig);  // would end the process without the scope (SIGINT, SIGHUP)
    EXPECT_EQ(SignalScope::received(), sig);
  }
  EXPECT_EQ(SignalScope::name(SIGTERM), "SIGTERM");
  g_previous_handler_ran = 0;
  std::raise(SIGTERM);
  EXPECT_EQ(g_previous_handler_ran, 1);
  std::signal(SIGTERM, SIG_DFL);
}
