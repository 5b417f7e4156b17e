// Speed of the simulated PUMA 762: kinematics, one ODE step, one command() period.
#include "ode_arm.hpp"
#include <humanpt/sim_robot/sim_robot.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace humanpt;

const Joints kQ = (Joints() << 10, -50, -40, 20, 50, -30).finished() * (kPi / 180);

void BM_Forward(benchmark::State& state) {
  const PumaKinematics k;
  for (auto _ : state) benchmark::DoNotOptimize(k.forward(kQ));
}
BENCHMARK(BM_Forward);

void BM_Jacobian(benchmark::State& state) {
  const PumaKinematics k;
  for (auto _ : state) benchmark::DoNotOptimize(k.jacobian(kQ));
}
BENCHMARK(BM_Jacobian);

void BM_Dls(benchmark::State& state) {
  // state.range(0) = 1: at the wrist singularity (the damped branch); 0: the exact inverse.
  const PumaKinematics k;
  Joints q = kQ;
  if (state.range(0)) q[4] = 0;
  const Twist v = (Twist() << 50, -20, 10, 0.1, 0.2, -0.3).finished();
  for (auto _ : state) benchmark::DoNotOptimize(k.dls(q, v, 0.05, 0.04));
}
BENCHMARK(BM_Dls)->Arg(0)->Arg(1);

void BM_OdeStep(benchmark::State& state) {
  OdeArmParams p;
  p.q0_rad = kQ;
  OdeArm arm(PumaKinematics(), p);
  arm.set_rates((Joints() << 0.01, -0.01, 0.01, 0.02, -0.02, 0.02).finished());
  for (auto _ : state) benchmark::DoNotOptimize(arm.step(0.001));
}
BENCHMARK(BM_OdeStep);

void BM_CommandPeriod(benchmark::State& state) {
  // One 28 ms period (28 steps of 1 ms), a moderate twist that reverses every 50 periods so the
  // arm stays in the workspace. The counter "sim_s" (a rate: shown as N/s) is simulated seconds per
  // wall-clock second.
  SimRobot robot{SimRobotParams{}};
  robot.start();
  FlangeTwist f;
  f.v_mm_s = Vec3(50, 20, -10);
  f.w_rad_s = Vec3(0.1, -0.1, 0.2);
  long n = 0;
  for (auto _ : state) {
    if (++n % 50 == 0) {
      f.v_mm_s = -f.v_mm_s;
      f.w_rad_s = -f.w_rad_s;
    }
    benchmark::DoNotOptimize(robot.command(f));
  }
  state.counters["sim_s"] =
      benchmark::Counter(robot.period_s() * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CommandPeriod)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
