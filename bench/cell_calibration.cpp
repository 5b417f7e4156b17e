// bench_cell_calibration: the cell from the TOB and the robot alone, on the simulator (docs/calibration.md).
//  1. --trials simulated cells, each built differently from its nominal config (baseline +-0.3 %, scale
//     factors +-0.3 %, image centres +-2 px, the TOB's sources +-0.06 mm, the mount +-3 mm / 0.5 deg; blob noise
//     as the renderer makes it, sigma 2 grey levels), calibrated from --stations stations: the errors of the
//     baseline, the layout, ^F T_C and the TOB in W against truth, with the same figures for ViSP's
//     closed-form hand-eye start (the baseline of the same run) and the ratio of errors to the reported SDs.
//  2. How many stations: the same for 4, 6, 10, 15 and 25 stations (fewer trials).
#include <humanpt/cell_calibration/calibrate.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

using namespace humanpt;
using namespace humanpt::cellcal;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The config with a random as-built cell in place of its truth section.
Config random_cell(const std::string& base_text, const std::string& name, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  char truth[1024];
  std::snprintf(truth, sizeof truth,
                "  truth:\n"
                "    psvs: {b: %.4f, au: %.3f, av: %.3f, u0R: %.3f, v0R: %.3f, u0L: %.3f, v0L: %.3f}\n"
                "    tob: {sources: {A: [%.4f, %.4f, 0.0], B: [%.4f, %.4f, 0.0], C: [%.4f, %.4f, 0.0]}}\n"
                "    fTc: [%.3f, %.3f, %.3f, %.3f, %.3f, %.3f]\n",
                100 * (1 + 0.003 * u(rng)), 1400 * (1 + 0.003 * u(rng)), 1400 * (1 + 0.003 * u(rng)), 636.2 + 2 * u(rng),
                509.1 + 2 * u(rng), 645.8 + 2 * u(rng), 511.4 + 2 * u(rng), 10 + 0.06 * u(rng), 0.06 * u(rng),
                0.06 * u(rng), 30 + 0.06 * u(rng), 20 + 0.06 * u(rng), 30 + 0.06 * u(rng), 3 * u(rng), 3 * u(rng),
                120 + 3 * u(rng), 0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
  const std::string key = "  truth:";
  const auto at = base_text.find(key);
  if (at == std::string::npos) throw std::runtime_error(name + ": no cell_calibration.truth section");
  return Config::from_string(base_text.substr(0, at) + truth, name);
}

struct Errors {
  double b_pct = 0, layout_mm = 0, fTc_mm = 0, fTc_deg = 0, tob_mm = 0, tob_deg = 0, start_fTc_mm = 0,
         start_fTc_deg = 0, rms_px = 0, z_b = 0, robot_s = 0, fit_ms = 0;
  bool ok = false;
};

Errors one(const Config& c, int stations) {
  Errors e;
  RunOptions o;
  o.stations = stations;
  o.handle_signals = false;
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationRun run = run_calibration(c, o);
  e.fit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!run.fitted || !run.fit.sd || !run.truth) {
    std::printf("    refused: %s\n", run.refusal.c_str());
    return e;
  }
  const SimTruth& t = *run.truth;
  const CellEstimate& x = run.fit.estimate;
  e.ok = true;
  e.b_pct = 100 * (x.psvs.b_mm - t.psvs.b_mm) / t.psvs.b_mm;
  e.z_b = (x.psvs.b_mm - t.psvs.b_mm) / run.fit.sd->b_mm;
  const auto l = x.layout_g(), lt = t.layout.sources_in_g();
  for (int i = 0; i < 3; ++i) e.layout_mm = std::max(e.layout_mm, (l[i] - lt[i]).norm());
  e.fTc_mm = (x.fTc.translation() - t.fTc.translation()).norm();
  e.fTc_deg = rotation_angle_deg(x.fTc.linear(), t.fTc.linear());
  e.start_fTc_mm = (run.start.fTc.translation() - t.fTc.translation()).norm();
  e.start_fTc_deg = rotation_angle_deg(run.start.fTc.linear(), t.fTc.linear());
  e.tob_mm = (x.wTg().translation() - t.wTg.translation()).norm();
  e.tob_deg = rotation_angle_deg(x.wTg().linear(), t.wTg.linear());
  e.rms_px = run.fit.rms_px;
  e.robot_s = run.acquisition.robot_time_s;
  return e;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}
double worst(const std::vector<double>& v) {
  double w = 0;
  for (double x : v) w = std::max(w, std::abs(x));
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_cell_calibration: the TOB-only cell calibration on the simulator"};
  std::string config = "configs/sim_calibrate_cell.yaml";
  int trials = 8, stations = 15, sweep_trials = 3;
  unsigned seed = 1;
  app.add_option("--config", config, "the simulated cell (a cell_calibration section with a truth subsection)");
  app.add_option("--trials", trials, "simulated cells at --stations stations");
  app.add_option("--stations", stations, "stations per calibration");
  app.add_option("--sweep-trials", sweep_trials, "cells per station count in the sweep (0: no sweep)");
  app.add_option("--seed", seed, "random cells' seed");
  CLI11_PARSE(app, argc, argv);
  const std::string base = read_file(config);
  std::mt19937 rng(seed);

  std::printf("1. %d simulated cells, %d stations each (renderer noise sigma 2 grey levels)\n", trials, stations);
  std::printf("   trial   b err %%   layout mm   fTc mm  fTc deg   TOB mm  TOB deg   rms px  b err/SD | ViSP start fTc mm  deg\n");
  std::vector<double> b, lay, fmm, fdeg, tmm, tdeg, smm, sdeg, zb, robot, wall;
  for (int k = 0; k < trials; ++k) {
    const Errors e = one(random_cell(base, config, rng), stations);
    if (!e.ok) continue;
    std::printf("   %5d %+9.4f %11.4f %8.4f %8.4f %8.4f %8.4f %8.4f %9.2f | %17.3f %5.3f\n", k, e.b_pct, e.layout_mm,
                e.fTc_mm, e.fTc_deg, e.tob_mm, e.tob_deg, e.rms_px, e.z_b, e.start_fTc_mm, e.start_fTc_deg);
    b.push_back(e.b_pct), lay.push_back(e.layout_mm), fmm.push_back(e.fTc_mm), fdeg.push_back(e.fTc_deg);
    tmm.push_back(e.tob_mm), tdeg.push_back(e.tob_deg), smm.push_back(e.start_fTc_mm), sdeg.push_back(e.start_fTc_deg);
    zb.push_back(e.z_b), robot.push_back(e.robot_s), wall.push_back(e.fit_ms);
  }
  double z2 = 0;
  for (double z : zb) z2 += z * z;
  std::printf("   worst: baseline %.4f %% (target 0.1 %%), layout %.4f mm (target 0.05 mm), fTc %.4f mm / %.4f deg, "
              "TOB %.4f mm / %.4f deg\n", worst(b), worst(lay), worst(fmm), worst(fdeg), worst(tmm), worst(tdeg));
  std::printf("   ViSP's closed-form start on the same data (nominal PSVS): fTc median %.3f mm / %.3f deg, worst %.3f mm / %.3f deg\n",
              median(smm), median(sdeg), worst(smm), worst(sdeg));
  std::printf("   RMS of baseline error / SD: %.2f (1 when the SDs are right; the renderer's own bias is not in them)\n",
              zb.empty() ? NAN : std::sqrt(z2 / zb.size()));
  std::printf("   robot time per calibration %.0f s (median), wall time (acquisition with rendering + fit) %.0f ms\n",
              median(robot), median(wall));

  if (sweep_trials > 0) {
    std::printf("\n2. How many stations (%d cells each; median / worst)\n", sweep_trials);
    std::printf("   stations   b err %%          layout mm        fTc mm           fTc deg\n");
    for (int n : {4, 6, 10, 15, 25}) {
      std::vector<double> sb, sl, sf, sd;
      for (int k = 0; k < sweep_trials; ++k) {
        const Errors e = one(random_cell(base, config, rng), n);
        if (!e.ok) continue;
        sb.push_back(std::abs(e.b_pct)), sl.push_back(e.layout_mm), sf.push_back(e.fTc_mm), sd.push_back(e.fTc_deg);
      }
      std::printf("   %8d   %.4f / %.4f  %.4f / %.4f  %.4f / %.4f  %.4f / %.4f\n", n, median(sb), worst(sb), median(sl),
                  worst(sl), median(sf), worst(sf), median(sd), worst(sd));
    }
  }
  return 0;
}
