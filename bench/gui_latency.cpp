// What the operator's window costs the loop: the teach loop's cycle period on the simulator (sim_static,
// unpaced, 800 cycles per run) without a window (baseline) and with the window's live controls, the
// snapshot slot and a live view + plot strip repainted at full rate in the GUI thread (offscreen Qt).
// Both run in the same process, alternately, so that they share the machine's load. Reported per run:
// p50 / p99 / max cycle period (ms); the p99 added latency is window p99 - baseline p99.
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
Periods run_once(bool window) {
  const Config config = Config::load(config_file());
  SessionOptions so;
  so.out_dir = (std::filesystem::temp_directory_path() / (window ? "humanpt_bench_gui_w" : "humanpt_bench_gui_b")).string();
  so.write_figures = false;
  so.handle_signals = false;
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
  while (!done) {
    if (window) {
      if (auto s = so.view->take()) {
        view.show_snapshot(s);
        view.repaint();  // paint now, at the loop's rate: the view is never behind by choice
      }
      plot.add(so.view->drain_points());
      plot.repaint();
    }
    QCoreApplication::processEvents();
    if (!window) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  loop.join();
  Periods p;
  for (std::size_t i = 11; i < stamps.size(); ++i)  // the first cycles place the arm and warm caches
    p.ms.push_back(1e3 * std::chrono::duration<double>(stamps[i] - stamps[i - 1]).count());
  return p;
}

void report(benchmark::State& state, bool window) {
  Periods all;
  for (auto _ : state) {
    Periods p = run_once(window);
    all.ms.insert(all.ms.end(), p.ms.begin(), p.ms.end());
  }
  state.counters["p50_ms"] = all.quantile(0.5);
  state.counters["p99_ms"] = all.quantile(0.99);
  state.counters["max_ms"] = all.quantile(1.0);
  state.counters["cycles"] = static_cast<double>(all.ms.size());
}

void BM_LoopPeriod_NoWindow(benchmark::State& state) { report(state, false); }
void BM_LoopPeriod_WindowLiveView(benchmark::State& state) { report(state, true); }

BENCHMARK(BM_LoopPeriod_NoWindow)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoopPeriod_WindowLiveView)->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  qputenv("QT_QPA_PLATFORM", qgetenv("QT_QPA_PLATFORM").isEmpty() ? QByteArray("offscreen") : qgetenv("QT_QPA_PLATFORM"));
  QApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
