// The files of a finished tip calibration (calibrate-tip and the window's tip page write the same).
#include <humanpt/calibration/live_tip.hpp>

#include <humanpt/atomic_file.hpp>
#include <humanpt/report/csv_sidecar.hpp>
#include <humanpt/report/plot.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

namespace humanpt::calibration {
namespace {

// poses.csv: one row per pause, with its distance from the calibrated pivot (the residual the tip
// calibration leaves at that pose), and its sidecar.
void write_poses_csv(const std::string& file, const std::vector<Pose>& poses, const std::vector<int>& cycles,
                     const TipResult* tip) {
  std::string text = "station,cycles,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,residual_mm\n";
  char buf[256];
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StateVector s = to_state(poses[i]);
    std::snprintf(buf, sizeof buf, "%zu,%d,%.6f,%.6f,%.6f,%.8f,%.8f,%.8f,", i, cycles[i], s.x_mm, s.y_mm, s.z_mm,
                  s.yaw_deg, s.pitch_deg, s.roll_deg);
    text += buf;
    if (tip) {
      std::snprintf(buf, sizeof buf, "%.6f", (poses[i] * tip->gTp_mm - tip->wPivot_mm).norm());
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
void write_plot(const std::string& file, const std::vector<Pose>& poses, const TipResult& tip) {
  std::vector<double> index, residual, radius;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    index.push_back(double(i));
    residual.push_back((poses[i] * tip.gTp_mm - tip.wPivot_mm).norm());
    radius.push_back((poses[i].translation() - tip.wPivot_mm).norm());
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
                      "tip calibration, " + std::to_string(poses.size()) + " poses (poses.csv, tob_tip.yaml)");
}

// calibration_error.json: the calibrated tip against the simulator's, named and with units.
void write_error_json(const std::string& file, const TipResult& tip, const Vec3& true_tip) {
  const nlohmann::json j{
      {"tip_error_mm", (tip.gTp_mm - true_tip).norm()},
      {"calibrated_gTp_mm", {tip.gTp_mm.x(), tip.gTp_mm.y(), tip.gTp_mm.z()}},
      {"true_gTp_mm", {true_tip.x(), true_tip.y(), true_tip.z()}},
      {"method", tip.method == TipMethod::Pivot ? "pivot" : "paper"},
      {"what", "|calibrated ^G t_P - the simulator's world.tip_mm| in the TOB frame G, mm"}};
  write_file_atomic(file, j.dump(2) + "\n");
}

}  // namespace

TipFiles LiveTipCalibration::write_outputs(const std::string& out_dir, const TipResult* tip) const {
  const std::filesystem::path dir(out_dir);
  TipFiles f;
  if (tip) {
    f.yaml = (dir / "tob_tip.yaml").string();
    write_tip_yaml(f.yaml, *tip);
  }
  f.poses_csv = (dir / "poses.csv").string();
  write_poses_csv(f.poses_csv, poses(), pose_cycles(), tip);
  if (!tip) return f;
  f.plot = (dir / "calibration.png").string();
  write_plot(f.plot, poses(), *tip);
  if (true_tip_) {
    f.error_json = (dir / "calibration_error.json").string();
    write_error_json(f.error_json, *tip, *true_tip_);
  }
  return f;
}

}  // namespace humanpt::calibration
