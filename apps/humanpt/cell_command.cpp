// humanpt calibrate-cell and check-cell: the cell (PSVS, ^F T_C, the TOB in W and its as-built layout)
// from the TOB and the robot alone, and the check that it has not drifted. The procedures are core's
// (core/cell_calibration/calibrate.hpp); this file parses options and prints.
#include "commands.hpp"
#include "number_option.hpp"

#include <humanpt/log.hpp>
#include <humanpt/cell_calibration/calibrate.hpp>
#include <humanpt/cell_calibration/cell_files.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <cstdio>
#include <memory>
#include <optional>

namespace humanpt::cli {
namespace {

struct CellOptions {
  std::string config, out_dir, against;
  int stations = 0;  // 0: the config's
  double max_rms_px = -1, rms_factor = -1;
  bool quiet = false;
};

cellcal::RunOptions run_options(const CellOptions& o) {
  cellcal::RunOptions r;
  if (o.stations > 0) r.stations = o.stations;
  if (!o.quiet)
    r.on_station = [](const cellcal::StationCapture& c) {
      std::printf("  station %2d: %s\n", c.index, c.complete() ? "three sources" : c.problem.c_str());
      std::fflush(stdout);
    };
  return r;
}

int calibrate_cell(const CellOptions& o) {
  const Config cfg = Config::load(o.config);
  std::printf("calibrate-cell: moving the arm through the stations (the robot is stopped at the end or on any fault)\n");
  std::fflush(stdout);
  const cellcal::CalibrationRun run = cellcal::run_calibration(cfg, run_options(o));
  std::vector<std::string> written;
  try {
    written = cellcal::write_calibration(o.out_dir, run, o.config);
  } catch (const InputError& e) {
    logging::writef(logging::Level::Error, "humanpt: calibrate-cell: %s", e.what());
    std::printf("%s", cellcal::calibration_report(run, o.config).c_str());
    return 3;
  }
  if (!o.quiet) std::printf("%s", cellcal::calibration_report(run, o.config).c_str());
  if (!run.refusal.empty()) logging::writef(logging::Level::Error, "humanpt: calibrate-cell: %s", run.refusal.c_str());
  for (const auto& w : written) std::printf("wrote %s\n", w.c_str());
  return run.exit_code;
}

int check_cell(const CellOptions& o) {
  const Config cfg = Config::load(o.config);
  const cellcal::CellReference ref =
      o.against.empty() ? cellcal::reference_from_config(cfg) : cellcal::read_reference(o.against);
  cellcal::CheckThresholds t;
  if (o.max_rms_px > 0) t.min_rms_px = o.max_rms_px, t.rms_factor = 0;
  if (o.rms_factor > 0) t.rms_factor = o.rms_factor;
  std::printf("check-cell: against %s%s\n", ref.file.c_str(),
              ref.tob_known ? "" : " (the config's PSVS and cell.fTc; the TOB is refitted)");
  std::fflush(stdout);
  const cellcal::CheckRun run = cellcal::run_check(cfg, ref, t, run_options(o));
  if (!run.refusal.empty()) {
    logging::writef(logging::Level::Error, "humanpt: check-cell: %s", run.refusal.c_str());
    return run.exit_code;
  }
  const cellcal::CheckResult& c = *run.check;
  if (!o.quiet) {
    std::printf("  station sources   rms_px   max_px  tob_mm  tob_deg\n");
    for (const auto& s : c.stations)
      std::printf("  %7d %7d %8.4f %8.4f %7.4f %8.4f\n", s.station, s.sources, s.rms_px, s.max_px, s.tob_offset_mm,
                  s.tob_offset_deg);
    if (ref.tob_known)
      std::printf("  TOB refitted alone: RMS %.4f px, moved %.4f mm / %.4f deg from the calibration\n", c.tob_free_rms_px,
                  c.tob_shift_mm, c.tob_shift_deg);
  }
  std::printf("%zu stations, %.0f s of robot time, robot stopped: %s\n", run.acquisition.captures.size(),
              run.acquisition.robot_time_s, run.acquisition.robot_stopped ? "yes" : "NO");
  std::printf("%s\n", c.verdict.c_str());
  return run.exit_code;
}

}  // namespace

void add_calibrate_cell_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CellOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate-cell", "The PSVS, the camera on the flange and the TOB in the cell from the TOB and the robot alone");
  cmd->add_option("--config", o->config, "YAML run config with a cell_calibration section")->required();
  cmd->add_option("--out", o->out_dir, "output folder (cell.yaml, reference.yaml, report.txt, PNGs)")->required();
  cmd->add_option("--stations", o->stations, "number of stations (default: cell_calibration.stations.count, 15)")
      ->check(CLI::Range(3, 200));
  cmd->add_flag("--quiet", o->quiet, "no per-station progress and no report on stdout");
  cmd->callback([o, &exit_code] { exit_code = calibrate_cell(*o); });
}

void add_check_cell_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CellOptions>();
  CLI::App* cmd = app.add_subcommand("check-cell", "Has the cell's calibration drifted? (a short station set; exit 1 on drift)");
  cmd->add_option("--config", o->config, "YAML run config (the one the replay will use)")->required();
  cmd->add_option("--against", o->against, "a calibrate-cell output folder (default: the config's psvs and cell.fTc)");
  cmd->add_option("--stations", o->stations, "number of stations (default: cell_calibration.check_stations, 5)")
      ->check(CLI::Range(3, 100));
  cmd->add_option("--max-rms-px", o->max_rms_px, "drift above this RMS residual, px (default: max(3 x the calibration's SD, 0.25))")
      ->check(NumberIn(NumberRange::positive(100)));
  cmd->add_option("--rms-factor", o->rms_factor, "drift above this many times the calibration's residual SD (default 3)")
      ->check(NumberIn(NumberRange::positive(1000)));
  cmd->add_flag("--quiet", o->quiet, "only the verdict");
  cmd->callback([o, &exit_code] { exit_code = check_cell(*o); });
}

}  // namespace humanpt::cli
