// What the operator's window costs the loop: the teach loop's cycle period on the simulator (sim_static,
// 800 cycles per run) without a window (baseline) and with the window's live controls, the snapshot
// slot and a live view + plot strip repainted at full rate in the GUI thread (offscreen Qt). Two modes:
//   paced/1   the robot's real period (28 ms, as the window runs it): the figure is the lateness of
//             each cycle, period - 28 ms (what the window adds to the 28 ms loop);
//   paced/0   unpaced (the simulator as fast as it can): every cycle of CPU the GUI thread takes on a
//             shared machine shows up in the loop's period (a worst case).
// Both variants run in the same process, one after the other, so that they share the machine's load.
// Reported: p50 / p99 / max (ms); the p99 added latency is window p99 - baseline p99 of the same mode.
//   nice -n 19 ./build/bin/bench_gui_latency [--benchmark_repetitions=3]
#include "live_view.hpp"
#include "plot_strip.hpp"

#include <humanpt/config.hpp>
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/live_view.hpp>
#include <humanpt/session/session.hpp>

#include <QApplication>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <vector>

namespace {

using namespace humanpt;
using Clock = std::chrono::steady_clock;

constexpr int kCycles = 800;

std::string config_file() {
  // The shipped config, unchanged but for an endless run (the bench stops it after kCycles).
  return HUMANPT_SOURCE_DIR "/configs/sim_static.yaml";
}

struct Periods {
  std::vector<double> ms;
  double quantile(double q) {
    if (ms.empty()) return 0;
    std::sort(ms.begin(), ms.end());
    return ms[static_cast<std::size_t>(q * (ms.size() - 1))];
  }
};

// One run: the loop in a thread (as the window runs it), the GUI thread painting when `window`.
Periods run_once(bool window, bool paced) {
  const Config config = Config::load(config_file());
  SessionOptions so;
  so.out_dir = (std::filesystem::temp_directory_path() / (window ? "humanpt_bench_gui_w" : "humanpt_bench_gui_b")).string();
  so.write_figures = false;
  so.handle_signals = false;
  so.pace_real_time = paced;
  std::vector<Clock::time_point> stamps;
  stamps.reserve(kCycles + 1);
  so.on_cycle = [&](const CycleView&) {
    stamps.push_back(Clock::now());
    return stamps.size() < static_cast<std::size_t>(kCycles);
  };
  if (window) {
    so.live = std::make_shared<LiveControls>();
    so.view = std::make_shared<SnapshotSlot>();
  }
  Session session(config, SessionParts::teach(config), so);
  std::atomic<bool> done{false};
  std::thread loop([&] {
    session.run();
    done = true;
  });
  gui::LiveView view;
  gui::PlotStrip plot;
  if (window) {
    view.resize(960, 768);
    plot.resize(960, 140);
    view.show();
    plot.show();
  }
  std::uint64_t shown = 0;
  while (!done) {
    // The GUI thread looks every millisecond; with a window it paints every new snapshot at once, so the
    // view runs at the loop's full rate (the window itself polls every 30 ms).
    if (window) {
      if (auto s = so.view->take()) {
        view.show_snapshot(s);
        view.repaint();
        plot.add(so.view->drain_points());
        plot.repaint();
        ++shown;
      }
    }
    QCoreApplication::processEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (window) std::fprintf(stderr, "window: %llu of %zu cycles shown\n", static_cast<unsigned long long>(shown), stamps.size());
  loop.join();
  Periods p;
  const double nominal_ms = paced ? 28.0 : 0.0;  // configs/sim_static.yaml: robot.period_s
  for (std::size_t i = 11; i < stamps.size(); ++i)  // the first cycles place the arm and warm caches
    p.ms.push_back(1e3 * std::chrono::duration<double>(stamps[i] - stamps[i - 1]).count() - nominal_ms);
  return p;
}

void report(benchmark::State& state, bool window) {
  Periods all;
  const bool paced = state.range(0) != 0;
  for (auto _ : state) {
    Periods p = run_once(window, paced);
    all.ms.insert(all.ms.end(), p.ms.begin(), p.ms.end());
  }
  state.counters["p50_ms"] = all.quantile(0.5);
  state.counters["p99_ms"] = all.quantile(0.99);
  state.counters["max_ms"] = all.quantile(1.0);
  state.counters["cycles"] = static_cast<double>(all.ms.size());
}

void BM_LoopPeriod_NoWindow(benchmark::State& state) { report(state, false); }
void BM_LoopPeriod_WindowLiveView(benchmark::State& state) { report(state, true); }

// Counters: for paced/1 the lateness over 28 ms, for paced/0 the period itself.
BENCHMARK(BM_LoopPeriod_NoWindow)->ArgName("paced")->Arg(1)->Arg(0)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoopPeriod_WindowLiveView)->ArgName("paced")->Arg(1)->Arg(0)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("offscreen") : qgetenv("QT_QPA_PLATFORM"));
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
