// humanpt calibrate-tip: live calibration of the TOB driver tip ^G t_P, on the simulator or a real
// robot. The ordinary teach session (core/session, the same as `humanpt run`) runs while the operator
//   1. (optional) shows the point P' alone — a small light mark where the tip will go — and the PSVS
//      measures it from the robot poses the servo passes through (eq. 10-11);
//   2. puts the tip on P' and tilts the TOB, pausing at each tilt. Each pause becomes one calibration
//      pose (StationCollector); the pivot least squares runs after every new pose, and with P' known
//      (measured in 1. or given as calibration.point_mm) so does the paper's eq. 12-13.
// In simulation, world.path: pivot is that operator, and the scene's truth gives the error.
#include "commands.hpp"
#include "session_print.hpp"

#include <humanpt/calibration/station_collector.hpp>
#include <humanpt/calibration/tip_calibration.hpp>
#include <humanpt/atomic_file.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/log.hpp>
#include <humanpt/report/csv_sidecar.hpp>
#include <humanpt/report/plot.hpp>
#include <humanpt/session/session.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

namespace humanpt::cli {
namespace {

/// The `calibration` section of a calibrate-tip config.
struct CalibrationParams {
  int poses = 30;                       ///< stop when this many distinct pauses were taken
  std::string method = "pivot";         ///< which estimate goes into tob_tip.yaml: pivot | paper
  std::optional<Vec3> point_mm;         ///< ^W t_P' when known beforehand (else measured, eq. 10-11)
  calibration::StationLimits stations;
  calibration::PivotLimits limits;
  std::string out_dir = "results/calibrate_tip";

  static CalibrationParams from_config(const Config& c) {
    CalibrationParams p;
    p.limits.max_condition_number = 100;  // a good set of tilts gives ~20
    const ConfigNode s = c.section("calibration");
    if (!s.defined()) return p;
    s.check_keys({"poses", "method", "point_mm", "min_cycles", "steady_deg", "steady_mm", "min_separation_deg",
                  "min_rotation_spread_deg", "max_condition_number", "out"});
    p.poses = s.get<int>("poses", p.poses);
    if (p.poses < 3) s.child("poses").fail("expected >= 3 (the pivot solve needs 3 poses)");
    p.method = s.get<std::string>("method", p.method);
    if (p.method != "pivot" && p.method != "paper") s.child("method").fail("expected pivot or paper, got \"" + p.method + "\"");
    if (s.has("point_mm")) p.point_mm = s.require<Vec3>("point_mm");
    p.stations.min_cycles = s.get<int>("min_cycles", p.stations.min_cycles);
    if (p.stations.min_cycles < 1) s.child("min_cycles").fail("expected >= 1 cycle");
    p.stations.steady_deg = s.get<double>("steady_deg", p.stations.steady_deg);
    if (!(p.stations.steady_deg > 0)) s.child("steady_deg").fail("expected > 0 deg");
    p.stations.steady_mm = s.get<double>("steady_mm", p.stations.steady_mm);
    if (!(p.stations.steady_mm > 0)) s.child("steady_mm").fail("expected > 0 mm");
    p.stations.min_separation_deg = s.get<double>("min_separation_deg", p.stations.min_separation_deg);
    if (p.stations.min_separation_deg < 0) s.child("min_separation_deg").fail("expected >= 0 deg");
    p.limits.min_rotation_spread_deg = s.get<double>("min_rotation_spread_deg", p.limits.min_rotation_spread_deg);
    p.limits.max_condition_number = s.get<double>("max_condition_number", p.limits.max_condition_number);
    if (s.has("out")) p.out_dir = c.resolve_path(s.require<std::string>("out"));
    return p;
  }
};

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

// poses.csv: one row per pause, with its distance from the calibrated pivot (the residual the tip
// calibration leaves at that pose), and its sidecar. Written after the calibration.
void write_stations_csv(const std::string& file, const std::vector<Pose>& stations, const std::vector<int>& cycles,
                        const std::optional<calibration::TipResult>& tip) {
  std::string text = "station,cycles,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,residual_mm\n";
  char buf[256];
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const StateVector s = to_state(stations[i]);
    std::snprintf(buf, sizeof buf, "%zu,%d,%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,", i, cycles[i], s.x_mm, s.y_mm, s.z_mm,
                  s.yaw_deg, s.pitch_deg, s.roll_deg);
    text += buf;
    if (tip) {
      std::snprintf(buf, sizeof buf, "%.6f", (stations[i] * tip->gTp_mm - tip->wPivot_mm).norm());
      text += buf;
    }
    text += '\n';
  }
  report::CsvDescription d;
  d.what = "the calibration poses of humanpt calibrate-tip: ^W T_G, the mean of each pause";
  d.frame = "W (the cell's world frame, PSVS_MODEL.md); the pose is that of the TOB frame G";
  d.columns = {{"station", "pause index"}, {"cycles", "servo cycles averaged in the pause"},
               {"x_mm", "x of G in W, mm"}, {"y_mm", "y of G in W, mm"}, {"z_mm", "z of G in W, mm"},
               {"yaw_deg", "yaw of G in W, deg"}, {"pitch_deg", "pitch of G in W, deg"}, {"roll_deg", "roll of G in W, deg"},
               {"residual_mm", "|^W T_G ^G t_P - pivot|: the tip's distance from the calibrated pivot at this pose, mm "
                               "(empty when no calibration was made)"}};
  report::write_csv_sidecar(file, d);
  write_file_atomic(file, text);  // complete or absent; throws with the path and the reason
}

// calibration.png: what the calibration did with each pose. Left: the residual per pose (the tip's
// distance from the pivot), right: the distance of G's origin from the pivot against the calibrated
// sphere radius |^G t_P| (all G origins lie on that sphere when the tip was held still).
std::string write_calibration_plot(const std::string& file, const std::vector<Pose>& stations,
                                   const calibration::TipResult& tip) {
  std::vector<double> index, residual, radius;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    index.push_back(double(i));
    residual.push_back((stations[i] * tip.gTp_mm - tip.wPivot_mm).norm());
    radius.push_back((stations[i].translation() - tip.wPivot_mm).norm());
  }
  const double r = tip.gTp_mm.norm(), last = index.empty() ? 0 : index.back();
  char title[64];
  std::snprintf(title, sizeof title, "residual per pose, RMS %.4f mm", tip.residual_rms_mm);  // as printed
  report::LinePlot res(title, "pose", "|T_G,i t_P - pivot| (mm)");
  res.add({index, residual, report::palette::kBlue, "residual", report::SeriesStyle::kLineAndMarkers});
  res.add_line({0, last}, {tip.residual_rms_mm, tip.residual_rms_mm}, report::palette::kGrey, "RMS");
  report::LinePlot sphere("G on the pivot sphere", "pose", "|G origin - pivot| (mm)");
  sphere.add({index, radius, report::palette::kBlue, "G origin", report::SeriesStyle::kMarkers});
  sphere.add_line({0, last}, {r, r}, report::palette::kOrange, "|^G t_P| (calibrated)");
  report::save_panels({res, sphere}, 2, file, 1400, 560,
                      "tip calibration, " + std::to_string(stations.size()) + " poses (poses.csv, tob_tip.yaml)");
  return file;
}

// calibration_error.json: the calibrated tip against the simulator's, named and with units.
void write_error_json(const std::string& file, const calibration::TipResult& chosen, const Vec3& true_tip) {
  const nlohmann::json j{
      {"tip_error_mm", (chosen.gTp_mm - true_tip).norm()},
      {"calibrated_gTp_mm", {chosen.gTp_mm.x(), chosen.gTp_mm.y(), chosen.gTp_mm.z()}},
      {"true_gTp_mm", {true_tip.x(), true_tip.y(), true_tip.z()}},
      {"method", chosen.method == calibration::TipMethod::Pivot ? "pivot" : "paper"},
      {"what", "|calibrated ^G t_P - the simulator's world.tip_mm| in the TOB frame G, mm"}};
  write_file_atomic(file, j.dump(2) + "\n");
}

int calibrate(const CalibrateOptions& o) {
  const Config cfg = Config::load(o.config);
  const CalibrationParams p = CalibrationParams::from_config(cfg);
  const std::string out_dir = !o.out_dir.empty() ? o.out_dir : p.out_dir;
  std::filesystem::create_directories(out_dir);

  calibration::StationCollector collector(p.stations);
  std::vector<calibration::CameraSample> marker;  // eq. 10-11 samples, taken before the TOB is seen
  Pose fTc = Pose::Identity();
  bool seen_tob = false;
  std::optional<Vec3> true_tip, true_point;  // from the simulator, for the error only

  std::printf("calibrate-tip: show P' alone (optional), then hold the tip on it and tilt the TOB, pausing "
              "about a second at each of %d tilts\n", p.poses);
  std::fflush(stdout);
  auto progress = [&](const CycleView& v) {
    const auto& st = collector.stations();
    std::printf("  pose %2zu/%d at t = %6.1f s (%d cycles)", st.size(), p.poses, v.t_s, collector.station_cycles().back());
    if (st.size() >= 3) {
      const auto r = calibration::tip_pivot(st, p.limits);
      std::printf("  pivot tip (%.3f, %.3f, %.3f) mm  residual %.3f mm", r.gTp_mm.x(), r.gTp_mm.y(), r.gTp_mm.z(),
                  r.residual_rms_mm);
    }
    std::printf("\n");
    std::fflush(stdout);
  };
  SessionOptions so;
  so.out_dir = out_dir;
  so.write_figures = false;  // the trajectory plots say nothing about a calibration
  so.on_cycle = [&](const CycleView& v) {
    bool new_pose = false;
    if (v.pose.ok) {
      seen_tob = true;
      new_pose = collector.add(v.wTc * v.pose.cTg);
      if (v.truth.valid) {
        true_tip = (v.truth.wTg.inverse() * v.truth.wTp).translation();
        true_point = v.truth.wTp.translation();
      }
    } else {
      new_pose = collector.interrupt();
      // One source alone before the TOB came into view: the mark on P'.
      if (!seen_tob && v.detection.pairs.size() == 1) {
        fTc = v.wTf.inverse() * v.wTc;
        marker.push_back({v.wTf, Pose::Identity(), v.detection.pairs[0].point_mm});
      }
    }
    if (new_pose && !o.quiet) progress(v);
    if (!o.quiet && v.cycle % 200 == 0 && v.cycle > 0) {
      char line[128];
      std::snprintf(line, sizeof line, "  t = %6.1f s: %s, %zu poses taken", v.t_s,
                    v.pose.ok ? "TOB in view" : seen_tob ? "TOB not in view" : marker.empty() ? "waiting" : "measuring P'",
                    collector.stations().size());
      logging::info(line);
    }
    return collector.stations().size() < static_cast<std::size_t>(p.poses);
  };
  Session session(cfg, SessionParts::teach(cfg), so);
  const SessionSummary run = session.run();
  if (collector.interrupt() && !o.quiet) std::printf("  pose %2zu/%d at the end of the run\n", collector.stations().size(), p.poses);
  print_end(run);
  const auto& stations = collector.stations();
  if (stations.size() < 3) {
    write_stations_csv(out_dir + "/poses.csv", stations, collector.station_cycles(), std::nullopt);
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
  if (collector.rejected_repeats())
    std::printf("note: %d pauses were too close to an earlier pose and not used\n", collector.rejected_repeats());

  const calibration::TipResult pivot = calibration::tip_pivot(stations, p.limits);
  std::optional<Vec3> point = p.point_mm;
  if (!marker.empty()) {
    point = calibration::measure_point_eq10_11(marker, fTc);
    std::printf("P' measured (eq. 10-11, %zu robot poses): [%.4f, %.4f, %.4f] mm", marker.size(), point->x(), point->y(),
                point->z());
    if (true_point) std::printf("  error %.4f mm", (*point - *true_point).norm());
    std::printf("\n");
  }
  std::optional<calibration::TipResult> paper;
  if (point) paper = calibration::tip_paper_eq12_13(stations, *point);
  print_result("pivot least squares", pivot, true_tip);
  if (paper) print_result("paper, eq. 12-13", *paper, true_tip);
  else std::printf("paper, eq. 12-13: not run (P' was neither shown alone nor given as calibration.point_mm)\n");
  if (p.method == "paper" && !paper) {
    logging::error("humanpt: calibrate-tip: calibration.method is paper but P' is unknown: show the mark on P' alone "
                   "before the TOB, or set calibration.point_mm");
    return 3;
  }
  const calibration::TipResult& chosen = p.method == "paper" ? *paper : pivot;
  for (const auto& w : chosen.warnings) std::printf("warning: %s\n", w.c_str());
  const std::string yaml = out_dir + "/tob_tip.yaml";
  calibration::write_tip_yaml(yaml, chosen);
  write_stations_csv(out_dir + "/poses.csv", stations, collector.station_cycles(), chosen);
  const std::string plot = write_calibration_plot(out_dir + "/calibration.png", stations, chosen);
  std::string error_file;
  if (true_tip) {
    error_file = out_dir + "/calibration_error.json";
    write_error_json(error_file, chosen, *true_tip);
    std::printf("simulated truth [%.4f, %.4f, %.4f] mm\n", true_tip->x(), true_tip->y(), true_tip->z());
  }
  std::printf("wrote %s (its tip line goes into the tob section of a run config), %s/poses.csv, %s, %s%s%s\n",
              yaml.c_str(), out_dir.c_str(), plot.c_str(), run.csv_path.c_str(), error_file.empty() ? "" : ", ",
              error_file.c_str());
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
