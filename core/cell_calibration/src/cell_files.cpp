#include <humanpt/cell_calibration/cell_files.hpp>

#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/session/params.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace humanpt::cellcal {

namespace {

std::string f(double v, int decimals = 4) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

std::string state_list(const Pose& p, int decimals = 6) {
  const auto a = to_state(p).as_array();
  std::string s = "[";
  for (int i = 0; i < 6; ++i) s += (i ? ", " : "") + f(a[i], decimals);
  return s + "]";
}

std::string vec_list(const Vec3& v, int decimals = 6) {
  return "[" + f(v.x(), decimals) + ", " + f(v.y(), decimals) + ", " + f(v.z(), decimals) + "]";
}

const char* kLabels[3] = {"A", "B", "C"};

std::string psvs_section(const PsvsParams& p) {
  std::ostringstream os;
  os << "psvs:\n  image_width: " << p.image_width << "\n  image_height: " << p.image_height << "\n  au: " << f(p.au, 6)
     << "\n  av: " << f(p.av, 6) << "\n  u0R: " << f(p.u0R, 6) << "\n  v0R: " << f(p.v0R, 6) << "\n  u0L: " << f(p.u0L, 6)
     << "\n  v0L: " << f(p.v0L, 6) << "\n  b: " << f(p.b_mm, 6) << "\n  mirror_thickness: " << f(p.mirror_thickness_mm, 6)
     << "\n  refraction_index: " << f(p.refraction_index, 6) << "\n  omega1_deg: " << f(p.omega1_deg, 6) << "\n";
  if (p.au_left) os << "  au_left: " << f(*p.au_left, 6) << "\n";
  if (p.av_left) os << "  av_left: " << f(*p.av_left, 6) << "\n";
  if (!p.distortion.empty()) {
    os << "  distortion: [";
    for (std::size_t i = 0; i < p.distortion.size(); ++i) os << (i ? ", " : "") << p.distortion[i];
    os << "]\n";
  }
  if (p.u0) os << "  u0: " << f(*p.u0, 6) << "\n";
  if (p.v0) os << "  v0: " << f(*p.v0, 6) << "\n";
  return os.str();
}

std::string cell_yaml(const CalibrationRun& run, const std::string& config_file) {
  const CellEstimate& e = run.fit.estimate;
  std::ostringstream os;
  os << "# humanpt calibrate-cell: the cell from the TOB and the robot alone (" << config_file << ", "
     << run.campaign.observations.size() << " views, RMS " << f(run.fit.rms_px) << " px; SDs in report.txt)\n"
     << "# In a run config: psvs: {from: <this file>}, cell: {from: <this file>}, and copy the tob lines.\n"
     << psvs_section(e.psvs) << "cell:\n  fTc: " << state_list(e.fTc) << "   # ^F T_C, mm / deg\n"
     << "tob:   # as built, in the TOB frame G (eq. 7-8)\n  sources:\n";
  const auto l = e.layout_g();
  for (int i = 0; i < 3; ++i) os << "    " << kLabels[i] << ": [" << f(l[i].x(), 5) << ", " << f(l[i].y(), 5) << ", 0.0]\n";
  os << "  source_diameter: " << f(run.nominal_layout.source_diameter_mm, 3) << "\n";
  return os.str();
}

std::string reference_yaml(const CalibrationRun& run) {
  const CellEstimate& e = run.fit.estimate;
  std::ostringstream os;
  os << "# humanpt calibrate-cell: what check-cell compares with\n" << psvs_section(e.psvs)
     << "reference:\n  fTc: " << state_list(e.fTc, 9) << "\n  sigma_px: " << f(run.fit.sigma_px, 6)
     << "\n  rms_px: " << f(run.fit.rms_px, 6) << "\n  sources_w_mm:\n";
  for (int i = 0; i < 3; ++i) os << "    " << kLabels[i] << ": " << vec_list(e.wP_mm[i], 6) << "\n";
  os << "  wTg: " << state_list(e.wTg(), 6) << "\n  stations: " << run.campaign.station_wTf.size() << "\n";
  return os.str();
}

}  // namespace

std::string calibration_report(const CalibrationRun& run, const std::string& config_file) {
  std::ostringstream os;
  const BundleResult& r = run.fit;
  const StationSpec& s = run.spec;
  os << "humanpt calibrate-cell: the cell from the TOB and the robot alone\nconfig: " << config_file << "\n\n";
  os << "Stations: " << run.stations.stations.size() << " generated around the TOB (dz " << f(s.dz_mm, 0) << " +- "
     << f(s.depth_spread_mm, 0) << " mm, tilt up to " << f(s.tilt_deg, 1) << " deg, spin up to +-" << f(s.spin_deg, 1)
     << " deg, aim within " << f(s.aim_spread_mm, 0) << " mm), " << run.stations.candidates_tried
     << " candidates tried, " << run.stations.rejected.size() << " out of reach or too near a limit\n";
  for (const auto& why : run.stations.rejected) os << "  rejected " << why << "\n";
  const AcquisitionResult& a = run.acquisition;
  os << "Acquisition: " << a.captures.size() << " stations visited, " << run.campaign.station_wTf.size() << " complete, "
     << f(a.robot_time_s, 1) << " s of robot time; fastest flange motion " << f(a.max_flange_linear_mm_s, 1)
     << " mm/s and " << f(a.max_flange_angular_deg_s, 1) << " deg/s (limits " << "100 mm/s, 60 deg/s); ended: "
     << to_string(a.end) << " (" << a.end_detail << "), robot stopped: " << (a.robot_stopped ? "yes" : "NO") << "\n";
  for (const auto& why : run.campaign.skipped) os << "  skipped " << why << "\n";
  os << "Spread: largest rotation between two stations " << f(run.spread.max_relative_rotation_deg, 1)
     << " deg, largest angle between motion axes " << f(run.spread.axis_spread_deg, 1) << " deg\n\n";
  if (!run.refusal.empty()) os << "REFUSED: " << run.refusal << "\n\n";
  if (!run.fitted) return os.str();

  os << "Fit: " << r.message << "\n  " << r.observations << " image coordinates, " << r.parameters
     << " free parameters; RMS residual " << f(r.rms_px) << " px (residual SD " << f(r.sigma_px) << " px), "
     << f(r.start_rms_px, 3) << " px from ViSP's hand-eye start; " << r.rejected.size() << " blob pair(s) left out as outliers\n";
  for (const auto& w : r.rejected) os << "  left out: " << w << "\n";
  os << "\n";
  const bool sim = run.truth.has_value();
  const CellSd sd = r.sd.value_or(CellSd{});
  const CellEstimate& e = r.estimate;
  const PsvsParams& n = run.nominal.psvs;
  os << "PSVS            nominal     calibrated         SD" << (sim ? "      truth      error  error/SD" : "") << "\n";
  const BoardPsvsSd bsd = run.board_psvs_sd.value_or(BoardPsvsSd{});  // 0: the config's numbers have no SD
  const struct {
    const char* name;
    double nom, est, sd, truth, board_sd;
  } rows[] = {{"au (px)", n.au, e.psvs.au, sd.au, sim ? run.truth->psvs.au : 0, bsd.au},
              {"av (px)", n.av, e.psvs.av, sd.av, sim ? run.truth->psvs.av : 0, bsd.av},
              {"u0R (px)", n.u0R, e.psvs.u0R, sd.u0R, sim ? run.truth->psvs.u0R : 0, bsd.u0R},
              {"v0R (px)", n.v0R, e.psvs.v0R, sd.v0R, sim ? run.truth->psvs.v0R : 0, bsd.v0R},
              {"u0L (px)", n.u0L, e.psvs.u0L, sd.u0L, sim ? run.truth->psvs.u0L : 0, bsd.u0L},
              {"v0L (px)", n.v0L, e.psvs.v0L, sd.v0L, sim ? run.truth->psvs.v0L : 0, bsd.v0L},
              {"b (mm)", n.b_mm, e.psvs.b_mm, sd.b_mm, sim ? run.truth->psvs.b_mm : 0, bsd.b_mm}};
  char line[256];
  for (const auto& q : rows) {
    std::snprintf(line, sizeof line, "%-10s %12.4f %14.4f %10.4f", q.name, q.nom, q.est, q.sd);
    os << line;
    if (sim) {
      std::snprintf(line, sizeof line, " %10.4f %+10.4f %9.2f", q.truth, q.est - q.truth, (q.est - q.truth) / q.sd);
      os << line;
    }
    os << "\n";
  }
  if (sim)
    os << "  baseline error " << f(100 * (e.psvs.b_mm - run.truth->psvs.b_mm) / run.truth->psvs.b_mm, 4) << " % (target 0.1 %)\n";
  os << "\n^F T_C (x y z mm, yaw pitch roll deg)\n  nominal     " << state_list(run.nominal.fTc, 4)
     << "\n  ViSP start  " << state_list(run.start.fTc, 4) << "\n  calibrated  " << state_list(e.fTc, 4)
     << "\n  SD: translation " << vec_list(sd.fTc_t_mm, 4) << " mm in F, small rotations about x y z of F "
     << vec_list(sd.fTc_r_deg, 4) << " deg\n";
  if (sim) {
    const Vec3 dt = e.fTc.translation() - run.truth->fTc.translation();
    os << "  truth       " << state_list(run.truth->fTc, 4) << "\n  error: " << f(dt.norm()) << " mm "
       << vec_list(dt, 4) << ", " << f(rotation_angle_deg(e.fTc.linear(), run.truth->fTc.linear())) << " deg; ViSP start "
       << f((run.start.fTc.translation() - run.truth->fTc.translation()).norm()) << " mm, "
       << f(rotation_angle_deg(run.start.fTc.linear(), run.truth->fTc.linear())) << " deg\n";
  }
  const Pose g = e.wTg();
  os << "\nTOB in W (^W T_G): " << state_list(g, 4) << "\n  SD: position " << vec_list(sd.wTg_t_mm, 4)
     << " mm, orientation (about x y z of W) " << vec_list(sd.wTg_r_deg, 4) << " deg\n";
  if (sim)
    os << "  error: " << f((g.translation() - run.truth->wTg.translation()).norm()) << " mm, "
       << f(rotation_angle_deg(g.linear(), run.truth->wTg.linear())) << " deg\n";
  os << "\nTOB layout as built, in G (mm)       SD" << (sim ? "                          error" : "") << "\n";
  const auto l = e.layout_g();
  const auto lt = sim ? run.truth->layout.sources_in_g() : l;
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    os << "  " << kLabels[i] << " " << vec_list(l[i], 4) << "  " << vec_list(sd.layout_g_mm[i], 4);
    if (sim) os << "  " << vec_list(l[i] - lt[i], 4), worst = std::max(worst, (l[i] - lt[i]).norm());
    os << "\n";
  }
  if (sim) os << "  worst source error " << f(worst) << " mm (target 0.05 mm)\n";
  {
    const TobLayout built{{l[0], l[1], l[2]}};
    const TobLayout nominal = [&] {
      TobLayout t;
      const CellEstimate& ne = run.nominal;
      const Pose gTw = ne.wTg().inverse();
      t.sources_mm = {gTw * ne.wP_mm[0], gTw * ne.wP_mm[1], gTw * ne.wP_mm[2]};
      return t;
    }();
    const auto sb = built.side_lengths_mm(), sn = nominal.side_lengths_mm();
    os << "  sides |BC| |CA| |AB|: " << f(sb[0]) << " " << f(sb[1]) << " " << f(sb[2]) << " mm (as drawn " << f(sn[0])
       << " " << f(sn[1]) << " " << f(sn[2]) << ")\n";
  }
  // Cross-check against the config's own values: when its psvs came from calibrate-psvs and its cell.fTc
  // from calibrate-handeye (the board-based calibrations), this says whether the two methods agree. With the
  // board calibration's SDs (psvs.from a psvs.yaml with psvs_sd) the difference is weighed by both: two
  // unbiased calibrations of one rig differ by sqrt(sd_cell^2 + sd_board^2) per parameter.
  {
    os << "\nCross-check against the config's values (board-based when psvs and cell.fTc came from calibrate-psvs\n"
          "and calibrate-handeye): calibrated - config, in SDs of this calibration and, where the config's numbers\n"
          "came with theirs, of both: the PSVS rows "
       << (run.board_psvs_sd ? "with " + run.board_psvs_sd->file + "'s psvs_sd" : std::string("this calibration's alone"))
       << "; the fTc rows " << (run.hand_eye_sd ? "with " + run.hand_eye_sd->file + "'s cell_sd" : std::string("this calibration's alone"))
       << "\n";
    int disagree = 0;
    auto item = [&](const std::string& name, double diff, double sdv, double other_sd, const char* unit) {
      const double both = std::sqrt(sdv * sdv + other_sd * other_sd);
      const double z = both > 0 ? diff / both : NAN;
      std::snprintf(line, sizeof line, "  %-16s %+10.4f %-3s %8.1f SD%s", name.c_str(), diff, unit, z, std::abs(z) > 3 ? "  DISAGREE" : "");
      os << line;
      if (other_sd > 0) {
        std::snprintf(line, sizeof line, "   (SD %.4f here, %.4f the config's)", sdv, other_sd);
        os << line;
      }
      os << "\n";
      disagree += std::abs(z) > 3;
    };
    for (const auto& q : rows) item(q.name, q.est - q.nom, q.sd, q.board_sd, "");
    const Vec3 dt = e.fTc.translation() - run.nominal.fTc.translation();
    const Eigen::AngleAxisd dr(Mat3(e.fTc.linear() * run.nominal.fTc.linear().transpose()));
    const Vec3 dv = rad2deg(dr.angle()) * dr.axis();
    const char* axes[3] = {"x", "y", "z"};
    const HandEyeSd hsd = run.hand_eye_sd.value_or(HandEyeSd{});
    for (int k = 0; k < 3; ++k) item(std::string("fTc t") + axes[k], dt[k], sd.fTc_t_mm[k], hsd.t_mm[k], "mm");
    for (int k = 0; k < 3; ++k) item(std::string("fTc rot ") + axes[k], dv[k], sd.fTc_r_deg[k], hsd.r_deg[k], "deg");
    os << "  " << disagree << " of 13 differ by more than 3 SD"
       << (disagree ? ": the config's values (or the board-based calibration they came from) do not describe this cell"
                    : ": the config agrees with this calibration")
       << "\n";
  }
  os << "\nPer station (RMS and largest residual px; the TOB as this station alone sees it against the fit)\n"
     << "  station sources   rms_px   max_px  tob_mm  tob_deg\n";
  for (const auto& st : r.stations) {
    std::snprintf(line, sizeof line, "  %7d %7d %8.4f %8.4f %7.4f %8.4f\n", st.station, st.sources, st.rms_px, st.max_px,
                  st.tob_offset_mm, st.tob_offset_deg);
    os << line;
  }
  for (const auto& w : outlier_stations(r.stations)) os << "WARNING " << w << "\n";
  os << "\nHow to read it: the RMS should be near the blob noise (a few hundredths of a px on a good image); a\n"
        "station whose RMS is several times the others' is a bad view (a reflection, a blob cut by the image edge):\n"
        "look at it. The SDs come from the fit's covariance scaled by the residual SD: a parameter whose SD is\n"
        "large is not determined by these stations (add tilt about another axis, more depth spread). Copy\n"
        "cell.yaml's values into the run config only when the SDs are small against what the task needs.\n";
  return os.str();
}

std::vector<std::string> write_calibration(const std::string& dir, const CalibrationRun& run, const std::string& config_file) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder (" + ec.message() + ")");
  const std::filesystem::path d(dir);
  std::vector<std::string> written;
  const std::string report = (d / "report.txt").string();
  write_file_atomic(report, calibration_report(run, config_file));
  written.push_back(report);
  if (!run.fitted || !run.fit.sd) return written;
  for (const auto& [name, text] : {std::pair<const char*, std::string>{"cell.yaml", cell_yaml(run, config_file)},
                                   {"reference.yaml", reference_yaml(run)}}) {
    const std::string p = (d / name).string();
    write_file_atomic(p, text);
    written.push_back(p);
  }
  const std::string st = (d / "stations.png").string(), rs = (d / "residuals.png").string();
  plot_stations(st, run.fit);
  written.push_back(st);
  plot_residuals(rs, run.fit);
  written.push_back(rs);
  return written;
}

CellReference read_reference(const std::string& dir) {
  const std::string file = (std::filesystem::path(dir) / "reference.yaml").string();
  if (!std::filesystem::exists(file))
    throw InputError(file + ": no such file (expected the folder of a calibrate-cell run)");
  const Config c = Config::load(file);
  c.root().check_keys({"psvs", "reference"});
  CellReference r;
  r.file = file;
  r.cell.psvs = PsvsParams::from_config(c.section("psvs"));
  const ConfigNode ref = c.section("reference");
  if (!ref.defined()) c.root().require_child("reference", "the calibration's reference section");
  ref.check_keys({"fTc", "sigma_px", "rms_px", "sources_w_mm", "wTg", "stations"});
  r.cell.fTc = from_state(ref.require<StateVector>("fTc"));
  r.sigma_px = ref.require_number("sigma_px", NumberRange::non_negative(100));
  const ConfigNode src = ref.require_child("sources_w_mm", "the sources A, B, C in W");
  src.check_keys({"A", "B", "C"});
  for (int i = 0; i < 3; ++i) r.cell.wP_mm[i] = src.require<Vec3>(kLabels[i]);
  if (!tob_frame_from_points(r.cell.wP_mm[0], r.cell.wP_mm[1], r.cell.wP_mm[2])) src.fail("the three sources are collinear");
  return r;
}

CellReference reference_from_config(const Config& config) {
  CellReference r;
  r.cell.psvs = PsvsParams::from_config(config.section("psvs"));
  r.cell.fTc = CellParams::from_config(config).fTc;
  r.tob_known = false;
  r.file = config.file();
  return r;
}

}  // namespace humanpt::cellcal
