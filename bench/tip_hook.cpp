// bench_tip_hook: what the tip calibration's per-cycle hook costs the loop (docs/operator.md, "The tip
// calibration page"). A synthetic operator (the mark on P' for 70 cycles, then 30 tilts of 40 still and
// 20 moving cycles about P', as the simulator's pivot scene) is fed to
//   baseline: LiveTipCalibration::add per cycle (what `humanpt calibrate-tip`'s hook does), and
//   window:   the same plus, on a new pose and every 10th cycle, a TipProgress copy published into a
//             LatestSlot that a second thread takes every millisecond (what the tip page's hook does),
// one after the other in the same process, --runs times each. Figures per cycle, microseconds.
#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/session/latest_slot.hpp>
#include "../core/calibration/tests/pivot_scene.hpp"  // the pivot truth (test helpers)

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

using namespace humanpt;
using namespace humanpt::calibration;

namespace {
using pivot_scene::tilted;

std::vector<TipObservation> operator_stream() {
  std::vector<TipObservation> s;
  const Pose fTc = from_state({0, 0, 120, 0, 0, 0});
  for (int k = 0; k < 70; ++k) {  // the mark alone
    Pose wTf = Pose::Identity();
    wTf.translation() = pivot_scene::kPivot_mm + Vec3(0.1 * k, 0, 720);
    s.push_back(pivot_scene::mark(wTf, fTc));
  }
  double ax0 = 0, ay0 = 0;
  for (int t = 0; t < 30; ++t) {
    const double r = t % 2 ? 5 : 10, a = t * 2.39996;  // cones of 10 and 5 deg, a golden angle apart
    const double ax = r * std::cos(a), ay = r * std::sin(a);
    for (int k = 1; k <= 20; ++k) {  // moving there
      TipObservation o;
      o.tob_seen = true;
      o.pairs = 3;
      o.wTg = tilted(ax0 + (ax - ax0) * k / 20.0, ay0 + (ay - ay0) * k / 20.0);
      s.push_back(o);
    }
    for (int k = 0; k < 40; ++k) {  // the pause
      TipObservation o;
      o.tob_seen = true;
      o.pairs = 3;
      o.wTg = tilted(ax, ay);
      s.push_back(o);
    }
    ax0 = ax, ay0 = ay;
  }
  s.push_back(TipObservation{});  // the last pause ends
  return s;
}

struct Figures {
  double mean_us = 0, p50_us = 0, p99_us = 0, max_us = 0;
  std::size_t poses = 0;
};

Figures run(const std::vector<TipObservation>& stream, bool window) {
  TipCalibrationParams p;
  LiveTipCalibration cal(p);
  LatestSlot<TipProgress> slot;
  std::atomic<bool> stop{false};
  std::thread taker;
  if (window)
    taker = std::thread([&] {
      while (!stop) {
        slot.take();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  std::vector<double> us;
  us.reserve(stream.size());
  std::uint64_t cycle = 0;
  for (const TipObservation& o : stream) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool new_pose = cal.add(o);
    if (window && (new_pose || cycle % 10 == 0)) slot.publish(std::make_shared<const TipProgress>(cal.progress()));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    ++cycle;
  }
  stop = true;
  if (taker.joinable()) taker.join();
  Figures f;
  f.poses = cal.poses().size();
  for (double v : us) f.mean_us += v;
  f.mean_us /= double(us.size());
  std::sort(us.begin(), us.end());
  f.p50_us = us[us.size() / 2];
  f.p99_us = us[static_cast<std::size_t>(0.99 * double(us.size() - 1))];
  f.max_us = us.back();
  return f;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_tip_hook: the tip calibration hook's cost per loop cycle, CLI against window"};
  int runs = 3;
  app.add_option("--runs", runs, "runs of each variant")->check(CLI::Range(1, 100));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // usage errors are 2 (docs/cli.md)
  }
  const std::vector<TipObservation> stream = operator_stream();
  std::printf("bench_tip_hook: %zu cycles per run (the mark, then 30 tilts), per cycle in us\n", stream.size());
  std::printf("| run | variant | poses | mean | p50 | p99 | max |\n|---|---|---|---|---|---|---|\n");
  for (int r = 0; r < runs; ++r)
    for (bool window : {false, true}) {
      const Figures f = run(stream, window);
      std::printf("| %d | %s | %zu | %.2f | %.2f | %.2f | %.1f |\n", r + 1,
                  window ? "window hook (add + progress copy + slot)" : "baseline (add only, the CLI's hook)", f.poses,
                  f.mean_us, f.p50_us, f.p99_us, f.max_us);
    }
  return 0;
}
