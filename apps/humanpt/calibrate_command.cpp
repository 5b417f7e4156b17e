// humanpt calibrate-tip: live calibration of the TOB driver tip ^G t_P, on the simulator or a real
// robot. The ordinary teach session (core/session, the same as `humanpt run`) runs while the operator
//   1. (optional) shows the point P' alone — a small light mark where the tip will go — and the PSVS
//      measures it from the robot poses the servo passes through (eq. 10-11);
//   2. puts the tip on P' and tilts the TOB, pausing at each tilt. Each pause becomes one calibration
//      pose (StationCollector); the pivot least squares runs after every new pose, and with P' known
//      (measured in 1. or given as calibration.point_mm) so does the paper's eq. 12-13.
// In simulation, world.path: pivot is that operator, and the scene's truth gives the error.
// The calibration itself (the `calibration` section, poses, estimates, output files) is core's
// LiveTipCalibration (core/calibration/live_tip.hpp), shared with the window's tip page; this file prints.
#include "commands.hpp"
#include "session_print.hpp"

#include <humanpt/calibration/live_tip.hpp>
#include <humanpt/config.hpp>
#include <humanpt/log.hpp>
#include <humanpt/session/session.hpp>
#include <humanpt/session/tip_observation.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

namespace humanpt::cli {
namespace {

struct CalibrateOptions {
  std::string config, out_dir;
  bool quiet = false;
};

void print_result(const char* name, const calibration::TipResult& r, const std::optional<Vec3>& truth) {
  std::printf("%-22s ^G t_P = [%9.4f, %9.4f, %9.4f] mm  residual RMS %.4f mm  %zu poses, spread %.1f deg", name,
              r.gTp_mm.x(), r.gTp_mm.y(), r.gTp_mm.z(), r.residual_rms_mm, r.n_poses, r.rotation_spread_deg);
  if (r.condition_number > 0) std::printf(", cond %.3g", r.condition_number);
  if (truth) std::printf("  error %.4f mm", (r.gTp_mm - *truth).norm());
  std::printf("\n");
}

int calibrate(const CalibrateOptions& o) {
  const Config cfg = Config::load(o.config);
  const calibration::TipCalibrationParams p = calibration::TipCalibrationParams::from_config(cfg);
  const std::string out_dir = !o.out_dir.empty() ? o.out_dir : p.out_dir;
  std::filesystem::create_directories(out_dir);
  calibration::LiveTipCalibration cal(p);

  std::printf("calibrate-tip: show P' alone (optional), then hold the tip on it and tilt the TOB, pausing "
              "about a second at each of %d tilts\n", p.poses);
  std::fflush(stdout);
  auto progress = [&](const CycleView& v) {
    std::printf("  pose %2zu/%d at t = %6.1f s (%d cycles)", cal.poses().size(), p.poses, v.t_s, cal.pose_cycles().back());
    if (const auto& r = cal.pivot())
      std::printf("  pivot tip (%.3f, %.3f, %.3f) mm  residual %.3f mm", r->gTp_mm.x(), r->gTp_mm.y(), r->gTp_mm.z(),
                  r->residual_rms_mm);
    std::printf("\n");
    std::fflush(stdout);
  };
  SessionOptions so;
  so.out_dir = out_dir;
  so.write_figures = false;  // the trajectory plots say nothing about a calibration
  so.on_cycle = [&](const CycleView& v) {
    const bool new_pose = cal.add(tip_observation(v));
    if (new_pose && !o.quiet) progress(v);
    if (!o.quiet && v.cycle % 200 == 0 && v.cycle > 0) {
      char line[128];
      std::snprintf(line, sizeof line, "  t = %6.1f s: %s, %zu poses taken", v.t_s, to_string(cal.phase()),
                    cal.poses().size());
      logging::info(line);
    }
    return !cal.complete();
  };
  Session session(cfg, SessionParts::teach(cfg), so);
  const SessionSummary run = session.run();
  if (cal.finish() && !o.quiet) std::printf("  pose %2zu/%d at the end of the run\n", cal.poses().size(), p.poses);
  print_end(run);
  const auto& stations = cal.poses();
  if (stations.size() < 3) {
    cal.write_outputs(out_dir, nullptr);  // poses.csv only
    char line[512];
    std::snprintf(line, sizeof line, "humanpt: calibrate-tip: only %zu distinct pauses were found in %.1f s (%d needed, "
                  "at least 3): hold the TOB still for %d cycles at each tilt, %.1f deg or more apart "
                  "(calibration.min_cycles, min_separation_deg); measurements in %s", stations.size(), run.simulated_s,
                  p.poses, p.stations.min_cycles, p.stations.min_separation_deg, run.csv_path.c_str());
    logging::error(line);
    return run.exit_code ? run.exit_code : 3;
  }
  if (stations.size() < static_cast<std::size_t>(p.poses))
    std::printf("warning: %zu of the %d poses asked for (the run ended first)\n", stations.size(), p.poses);
  if (cal.rejected_repeats())
    std::printf("note: %d pauses were too close to an earlier pose and not used\n", cal.rejected_repeats());

  const calibration::TipResult& pivot = *cal.pivot();
  if (cal.point_measured()) {
    const Vec3 point = *cal.point_mm();
    std::printf("P' measured (eq. 10-11, %zu robot poses): [%.4f, %.4f, %.4f] mm", cal.point_samples(), point.x(),
                point.y(), point.z());
    if (cal.true_wPprime_mm()) std::printf("  error %.4f mm", (point - *cal.true_wPprime_mm()).norm());
    std::printf("\n");
  }
  const std::optional<calibration::TipResult>& paper = cal.paper();
  print_result("pivot least squares", pivot, cal.true_gTp_mm());
  if (paper) print_result("paper, eq. 12-13", *paper, cal.true_gTp_mm());
  else std::printf("paper, eq. 12-13: not run (P' was neither shown alone nor given as calibration.point_mm)\n");
  const calibration::TipResult* chosen = cal.chosen();
  if (!chosen) {  // the paper's method without P'
    logging::error("humanpt: calibrate-tip: calibration.method is paper but P' is unknown: show the mark on P' alone "
                   "before the TOB, or set calibration.point_mm");
    return 3;
  }
  for (const auto& w : chosen->warnings) std::printf("warning: %s\n", w.c_str());
  const calibration::TipFiles files = cal.write_outputs(out_dir, chosen);
  if (const auto& t = cal.true_gTp_mm()) std::printf("simulated truth [%.4f, %.4f, %.4f] mm\n", t->x(), t->y(), t->z());
  std::printf("wrote %s (its tip line goes into the tob section of a run config), %s, %s, %s%s%s\n",
              files.yaml.c_str(), files.poses_csv.c_str(), files.plot.c_str(), run.csv_path.c_str(),
              files.error_json.empty() ? "" : ", ", files.error_json.c_str());
  return run.exit_code;
}

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate-tip", "Live calibration of the TOB driver tip (simulator or robot)");
  cmd->add_option("--config", opts->config, "YAML config: a run config plus a calibration section")->required();
  cmd->add_option("--out", opts->out_dir, "output folder (default: calibration.out or results/calibrate_tip)");
  cmd->add_flag("--quiet", opts->quiet, "no per-pose progress");
  cmd->callback([opts, &exit_code] { exit_code = calibrate(*opts); });
}

}  // namespace humanpt::cli
