// Report texts and plots (report.hpp).
#include "format.hpp"

#include <humanpt/handeye/report.hpp>

#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/report/plot.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>

namespace humanpt::handeye {
namespace {

std::string state_row(const Pose& p) {
  const auto s = to_state(p).as_array();
  return detail::format("%10.3f %10.3f %10.3f %10.4f %10.4f %10.4f", s[0], s[1], s[2], s[3], s[4], s[5]);
}

nlohmann::json held_out_json(const HeldOut& h) {
  nlohmann::json x{{"done", h.done}};
  if (h.done) x["stations"] = h.stations, x["rms_mm"] = h.rms_mm, x["rms_deg"] = h.rms_deg, x["rms_residual"] = h.rms_residual, x["worst_mm"] = h.worst_mm;
  else x["reason"] = h.reason;
  return x;
}

std::array<double, 9> intrinsics_of(const calib::CameraModel& c) {
  return {c.fx, c.fy, c.cx, c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]};
}

std::string intrinsics_text(const IntrinsicsResult& I) {
  std::string t = detail::format("\n== Intrinsics (--refine-intrinsics %s)\n", to_string(I.mode));
  const auto f = intrinsics_of(I.file), u = intrinsics_of(I.used);
  const bool refined = I.mode != IntrinsicsMode::fixed;
  const int n = I.mode == IntrinsicsMode::all ? 9 : 4;
  t += detail::format("  %-4s %14s %12s", "", "camera file", "file SD");
  if (refined) t += detail::format(" %14s %12s %12s %9s", "refined", "SD", "change", "change/SD");
  t += "\n";
  for (int k = 0; k < 9; ++k) {
    const std::size_t i = std::size_t(k);
    const char* fmt = k < 4 ? " %14.4f" : " %14.7f";
    t += detail::format("  %-4s", calib::kParameterNames[i]);
    t += detail::format(fmt, f[i]);
    t += I.file_sd[i] > 0 ? detail::format(k < 4 ? " %12.4f" : " %12.7f", I.file_sd[i]) : detail::format(" %12s", "unknown");
    if (refined && k < n) {
      t += detail::format(fmt, u[i]) + detail::format(k < 4 ? " %12.4f" : " %12.7f", I.sd[i]);
      t += detail::format(k < 4 ? " %12.4f" : " %12.7f", u[i] - f[i]);
      if (I.file_sd[i] > 0) t += detail::format(" %9.2f", (u[i] - f[i]) / I.file_sd[i]);
    } else if (refined) {
      t += "   (held fixed)";
    }
    t += "\n";
  }
  if (!refined) t += "  held fixed (the camera file's)\n";
  else t += "  change/SD: the change in units of the file's SD (the prior's); fx fy cx cy in px\n";
  return t;
}

}  // namespace

std::string hand_eye_yaml(const HandEyeResult& r) {
  const auto s = to_state(r.fTc).as_array();
  const auto& sd = r.sd.sd_state;
  std::string y = "# Hand-eye calibration (humanpt calibrate-handeye): the camera on the flange, ^F T_C.\n";
  y += detail::format("# standard deviations: x %.3f y %.3f z %.3f mm, yaw %.4f pitch %.4f roll %.4f deg; residual RMS %.3f %s\n",
         sd[0], sd[1], sd[2], sd[3], sd[4], sd[5], r.rms, r.pixels ? "px" : "mm");
  y += detail::format("cell:\n  fTc: [%.4f, %.4f, %.4f, %.5f, %.5f, %.5f]\n", s[0], s[1], s[2], s[3], s[4], s[5]);
  // Machine-readable, for a run config's `cell: {from: hand_eye.yaml}` and calibrate-cell's cross-check:
  // translation along and rotation about the flange's axes (the rotation as a small turn applied in F).
  const auto& l = r.sd.sd_local;
  bool known = true;  // not when the covariance could not be computed (zeros): then no SDs rather than wrong ones
  for (double v : l) known = known && std::isfinite(v) && v > 0;
  if (!known) return y;
  y += "# the SDs along and about the flange's axes x y z (mm, deg), which calibrate-cell's cross-check reads\n";
  y += detail::format("cell_sd:\n  fTc_flange: [%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]\n", l[0], l[1], l[2], l[3], l[4], l[5]);
  return y;
}

std::string report_text(const HandEyeResult& r, const std::vector<RefusedInput>& refused, const std::string& header) {
  const char* unit = r.pixels ? "px" : "mm";
  std::string t = header;
  const auto s = to_state(r.fTc).as_array();
  const auto& sd = r.sd.sd_state;
  t += "\n== Result: fTc (camera on the flange), refined on every point from " + r.start_method + "\n";
  t += detail::format("  x %.3f +- %.3f mm   y %.3f +- %.3f mm   z %.3f +- %.3f mm\n", s[0], sd[0], s[1], sd[1], s[2], sd[2]);
  t += detail::format("  yaw %.4f +- %.4f deg   pitch %.4f +- %.4f deg   roll %.4f +- %.4f deg\n", s[3], sd[3], s[4], sd[4], s[5], sd[5]);
  const auto& l = r.sd.sd_local;
  t += detail::format("  SD in the flange frame: translation %.3f %.3f %.3f mm, rotation about x y z %.4f %.4f %.4f deg\n", l[0], l[1], l[2], l[3], l[4], l[5]);
  if (r.pixels) {
    const IntrinsicsResult& I = r.intrinsics;
    const auto& h = I.fTc_sd_hand_eye_only.sd_local;
    if (I.mode != IntrinsicsMode::fixed)
      t += detail::format("  the SDs include the intrinsics' uncertainty (refined jointly, %s%s); were they exact: %.3f %.3f %.3f mm, %.4f %.4f %.4f deg\n",
                          I.prior ? "with the camera file's as the prior" : "from the stations alone: the camera file gives no uncertainty",
                          I.propagated ? "; the held lens's covariance propagated" : "", h[0], h[1], h[2], h[3], h[4], h[5]);
    else if (I.propagated)
      t += detail::format("  the SDs include the camera file's intrinsics' uncertainty (its %s propagated); the hand-eye alone: %.3f %.3f %.3f mm,"
                          " %.4f %.4f %.4f deg\n", I.full_covariance ? "covariance" : "SDs", h[0], h[1], h[2], h[3], h[4], h[5]);
    else
      t += "  the SDs EXCLUDE the intrinsics' uncertainty (the camera file gives none): with intrinsics from a calibration they are\n"
           "  optimistic; use calibrate-camera's camera.yaml, or --refine-intrinsics\n";
  }
  t += detail::format("  residual RMS %.3f %s over %d points (sigma %.3f %s per coordinate)\n", r.rms, unit, r.points, r.sigma, unit);
  t += detail::format("  target in the base: %s (x y z mm, yaw pitch roll deg)\n", state_row(r.bTo).c_str());
  if (r.pixels) t += detail::format("  the corners' own noise (each station's PnP residual, pooled): %.3f px per coordinate\n", r.corner_sigma_px);
  if (r.arm_model) t += "  the arm's pose error modelled (a correction per station with the given prior; column arm_mm, arm_deg)\n";
  if (r.variances.done)
    t += detail::format("  SDs estimated from the residuals (variance components, %d iterations%s): observations %.4f %s, the arm %.3f mm"
                        " and %.4f deg per axis (redundancy %.1f, %.1f, %.1f)%s\n", r.variances.iterations,
                        r.variances.converged ? "" : ", NOT settled", r.variances.observation_sd, unit, r.variances.robot_sd_mm,
                        r.variances.robot_sd_deg, r.variances.redundancy[0], r.variances.redundancy[1], r.variances.redundancy[2],
                        r.variances.note.empty() ? "" : ("; " + r.variances.note).c_str());
  t += detail::format("  target scale used %.5f; the scale the robot's motion fits: %.5f +- %.5f\n", r.scale, r.fitted_scale, r.fitted_scale_sd);
  t += detail::format("  motions: largest rotation between stations %.1f deg, motion axes within %.1f deg of the main one\n",
         r.largest_rotation_deg, r.axis_spread_deg);

  if (r.pixels) t += intrinsics_text(r.intrinsics);

  t += "\n== Every method (the target's pose in the base from each station: spread = RMS about the mean)\n";
  t += detail::format("  %-18s %10s %10s %10s %10s %10s %10s | %8s %8s | %9s %9s | %8s | %9s %9s\n", "method", "x_mm", "y_mm", "z_mm", "yaw_deg",
         "pitch_deg", "roll_deg", "d_mm", "d_deg", "spread_mm", "spr_deg", (std::string("rms_") + unit).c_str(), "shuf_mm", "shuf_deg");
  for (const auto& m : r.methods) {
    if (!m.solution.ok) {
      t += detail::format("  %-18s FAILED: %s\n", m.solution.method.c_str(), m.solution.failure.c_str());
      continue;
    }
    const auto [dmm, ddeg] = pose_difference(m.solution.fTc, r.fTc);
    t += detail::format("  %-18s %s | %8.3f %8.4f | %9.3f %9.4f | %8.3f | %9.3f %9.4f\n", m.solution.method.c_str(), state_row(m.solution.fTc).c_str(),
           dmm, ddeg, m.spread_mm, m.spread_deg, m.rms, m.shuffled_max_mm, m.shuffled_max_deg);
  }
  t += detail::format("  %-18s %s | %8.3f %8.4f | %9.3f %9.4f | %8.3f | %9.3f %9.4f\n", "refined (this)", state_row(r.fTc).c_str(), 0.0, 0.0,
         r.refined_spread_mm, r.refined_spread_deg, r.rms, r.shuffled.max_mm, r.shuffled.max_deg);
  t += "  d_mm, d_deg: distance to the refined fTc; shuf: largest change over the shuffled-order runs\n";

  // The spread favours the method that minimised it on these stations (Horaud's rotation minimises the
  // orientation spread, to second order in the angles); a station the solution was not made from does not.
  t += "\n== Held out (each station in turn left out, every method solved on the others, then asked where the target is at it)\n";
  if (!r.refined_held_out.done) {
    t += "  not done: " + r.refined_held_out.reason + "\n";
  } else {
    t += detail::format("  %-18s %9s %9s %9s %9s %9s\n", "method", "rms_mm", "rms_deg", (std::string("res_") + unit).c_str(), "worst_mm", "stations");
    auto row = [&](const std::string& name, const HeldOut& h) {
      if (!h.done) t += detail::format("  %-18s not done: %s\n", name.c_str(), h.reason.c_str());
      else t += detail::format("  %-18s %9.3f %9.4f %9.3f %9.3f %9d\n", name.c_str(), h.rms_mm, h.rms_deg, h.rms_residual, h.worst_mm, h.stations);
    };
    for (const auto& m : r.methods)
      if (m.solution.ok) row(m.solution.method, m.held_out);
    row("refined (this)", r.refined_held_out);
    t += "  rms_mm, rms_deg: the target's pose seen from the left-out station against the one the others predict, RMS over the\n"
         "  stations (a recorded point's error); res_" + std::string(unit) + ": the left-out station's own residual RMS under that prediction\n";
  }

  t += "\n== Stations (target offset: its position in the base seen from this station minus the refined one)\n";
  t += detail::format("  %-28s %-5s %-3s %8s %9s %9s %9s %9s %9s %8s %8s %8s %8s\n", "station", "used", "cf", (std::string("rms_") + unit).c_str(), "dx_mm",
         "dy_mm", "dz_mm", "|d|_mm", "angle_deg", "loo_mm", "loo_deg", "ho_mm", "ho_deg");
  for (std::size_t i = 0; i < r.stations.size(); ++i) {
    const auto& st = r.stations[i];
    const std::string shown = std::filesystem::path(st.name).filename().string();  // the column; JSON has the whole name
    if (!st.used) {
      t += detail::format("  %-28s no    -   %s\n", shown.c_str(), st.problem.c_str());
      continue;
    }
    const double lmm = r.leave_one_out.done ? r.leave_one_out.per_run_mm[i] : NAN;
    const double ldeg = r.leave_one_out.done ? r.leave_one_out.per_run_deg[i] : NAN;
    const HeldOut& h = r.refined_held_out;
    const double hmm = h.done ? h.per_station_mm[i] : NAN, hdeg = h.done ? h.per_station_deg[i] : NAN;
    const std::string ho = std::isfinite(hmm) ? detail::format("%8.3f %8.4f", hmm, hdeg) : detail::format("%8s %8s", "-", "-");
    t += detail::format("  %-28s %-5s %-3s %8.3f %9.3f %9.3f %9.3f %9.3f %9.4f %8.3f %8.4f %s%s\n", shown.c_str(), "yes",
           st.used_by_closed_form ? "yes" : "no", st.rms, st.target_offset_mm.x(), st.target_offset_mm.y(), st.target_offset_mm.z(),
           st.target_offset_mm.norm(), st.target_angle_deg, lmm, ldeg, ho.c_str(), st.outlier ? "  OUTLIER" : "");
    if (r.arm_model) t.insert(t.size() - 1, detail::format("   arm_mm %.3f arm_deg %.4f", st.arm_correction_mm, st.arm_correction_deg));
    if (st.turned_deg) t.insert(t.size() - 1, detail::format("  (found turned %d deg, put back)", st.turned_deg));
  }
  t += "  cf: used by the closed forms (stations too close in rotation to an earlier one are left to the refinement)\n"
       "  loo: how far fTc moves without this station; ho: the target seen from this station against where the others put it\n";
  for (const auto& x : refused) t += detail::format("  %-28s REFUSED: %s\n", x.name.c_str(), x.reason.c_str());

  t += "\n== Stability\n";
  if (r.leave_one_out.done)
    t += detail::format("  leave-one-out: fTc moves by at most %.3f mm and %.4f deg when one station is left out\n", r.leave_one_out.max_mm, r.leave_one_out.max_deg);
  else t += "  leave-one-out not done: " + r.leave_one_out.reason + "\n";
  if (r.shuffled.done)
    t += detail::format("  shuffled order (%zu runs, closed forms included): fTc moves by at most %.4f mm and %.5f deg\n", r.shuffled.per_run_mm.size(),
           r.shuffled.max_mm, r.shuffled.max_deg);
  else t += "  shuffled order not done: " + r.shuffled.reason + "\n";

  t += "\n== Warnings\n";
  if (r.warnings.empty()) t += "  none\n";
  for (const auto& w : r.warnings) t += "  WARNING: " + w.reason + "\n    what to do: " + w.remedy + "\n";
  return t;
}

std::string report_json(const HandEyeResult& r, const std::vector<RefusedInput>& refused) {
  using nlohmann::json;
  auto state = [](const Pose& p) { return json(to_state(p).as_array()); };
  json j;
  j["unit"] = r.pixels ? "px" : "mm";
  j["fTc"] = state(r.fTc);
  j["fTc_sd"] = r.sd.sd_state;
  j["fTc_sd_flange"] = r.sd.sd_local;
  j["bTo"] = state(r.bTo);
  j["corner_sigma_px"] = r.corner_sigma_px, j["arm_model"] = r.arm_model;
  if (r.pixels) {
    const IntrinsicsResult& I = r.intrinsics;
    j["intrinsics"] = {{"mode", to_string(I.mode)}, {"names", calib::kParameterNames}, {"file", intrinsics_of(I.file)},
                       {"file_sd", I.file_sd}, {"used", intrinsics_of(I.used)}, {"used_sd", I.sd}, {"prior", I.prior},
                       {"full_covariance", I.full_covariance}, {"propagated", I.propagated},
                       {"fTc_sd_flange_hand_eye_only", I.fTc_sd_hand_eye_only.sd_local}};
  }
  if (r.variances.done)
    j["variance_components"] = {{"converged", r.variances.converged}, {"iterations", r.variances.iterations},
                                {"observation_sd", r.variances.observation_sd}, {"robot_sd_mm", r.variances.robot_sd_mm},
                                {"robot_sd_deg", r.variances.robot_sd_deg}, {"redundancy", r.variances.redundancy}, {"note", r.variances.note}};
  j["rms"] = r.rms, j["sigma"] = r.sigma, j["points"] = r.points, j["start_method"] = r.start_method;
  j["scale"] = r.scale, j["fitted_scale"] = r.fitted_scale, j["fitted_scale_sd"] = r.fitted_scale_sd;
  j["largest_rotation_deg"] = r.largest_rotation_deg, j["axis_spread_deg"] = r.axis_spread_deg;
  j["refined_spread_mm"] = r.refined_spread_mm, j["refined_spread_deg"] = r.refined_spread_deg;
  j["refined_held_out"] = held_out_json(r.refined_held_out);
  for (const auto& m : r.methods) {
    json x{{"method", m.solution.method}, {"ok", m.solution.ok}};
    if (m.solution.ok) {
      x["fTc"] = state(m.solution.fTc);
      x["spread_mm"] = m.spread_mm, x["spread_deg"] = m.spread_deg, x["rms"] = m.rms;
      x["shuffled_max_mm"] = m.shuffled_max_mm, x["shuffled_max_deg"] = m.shuffled_max_deg;
      x["held_out"] = held_out_json(m.held_out);
    } else {
      x["failure"] = m.solution.failure;
    }
    j["methods"].push_back(x);
  }
  for (std::size_t i = 0; i < r.stations.size(); ++i) {
    const auto& s = r.stations[i];
    json x{{"name", s.name}, {"used", s.used}};
    if (!s.used) x["problem"] = s.problem;
    else {
      x["rms"] = s.rms, x["target_offset_mm"] = {s.target_offset_mm.x(), s.target_offset_mm.y(), s.target_offset_mm.z()};
      x["target_angle_deg"] = s.target_angle_deg, x["used_by_closed_form"] = s.used_by_closed_form, x["outlier"] = s.outlier;
      if (r.arm_model) x["arm_correction_mm"] = s.arm_correction_mm, x["arm_correction_deg"] = s.arm_correction_deg;
      x["turned_deg"] = s.turned_deg;
      if (r.leave_one_out.done) x["leave_one_out_mm"] = r.leave_one_out.per_run_mm[i], x["leave_one_out_deg"] = r.leave_one_out.per_run_deg[i];
      if (r.refined_held_out.done && std::isfinite(r.refined_held_out.per_station_mm[i]))
        x["held_out_mm"] = r.refined_held_out.per_station_mm[i], x["held_out_deg"] = r.refined_held_out.per_station_deg[i];
    }
    j["stations"].push_back(x);
  }
  for (const auto& x : refused) j["refused"].push_back({{"name", x.name}, {"reason", x.reason}});
  auto stab = [](const Stability& s) {
    json x{{"done", s.done}};
    if (s.done) x["max_mm"] = s.max_mm, x["max_deg"] = s.max_deg;
    else x["reason"] = s.reason;
    return x;
  };
  j["leave_one_out"] = stab(r.leave_one_out);
  j["shuffled"] = stab(r.shuffled);
  j["warnings"] = json::array();
  for (const auto& w : r.warnings) j["warnings"].push_back({{"reason", w.reason}, {"remedy", w.remedy}});
  return j.dump(2) + "\n";
}

void plot_stations(const std::string& path, const HandEyeResult& r) {
  using namespace report;
  std::vector<double> x, rms, off, ang, loo, xo, rmso;
  for (std::size_t i = 0; i < r.stations.size(); ++i) {
    const auto& s = r.stations[i];
    if (!s.used) continue;
    x.push_back(static_cast<double>(i + 1)), rms.push_back(s.rms), off.push_back(s.target_offset_mm.norm());
    ang.push_back(s.target_angle_deg);
    loo.push_back(r.leave_one_out.done ? r.leave_one_out.per_run_mm[i] : NAN);
    if (s.outlier) xo.push_back(static_cast<double>(i + 1)), rmso.push_back(s.rms);
  }
  const std::string unit = r.pixels ? "px" : "mm";
  LinePlot a("Residual RMS per station", "station", "RMS, " + unit);
  a.add(Series{x, rms, palette::kBlue, "station RMS", SeriesStyle::kLineAndMarkers});
  a.add_line({x.front(), x.back()}, {r.rms, r.rms}, palette::kGrey, "overall RMS");
  if (!xo.empty()) a.add(Series{xo, rmso, palette::kVermilion, "outlier", SeriesStyle::kMarkers, 0, 6});
  LinePlot b("Target position in the base seen from each station", "station", "offset from the refined pose, mm");
  b.add(Series{x, off, palette::kOrange, "|offset| mm", SeriesStyle::kLineAndMarkers});
  LinePlot c("Target orientation seen from each station", "station", "angle to the refined pose, deg");
  c.add(Series{x, ang, palette::kGreen, "angle deg", SeriesStyle::kLineAndMarkers});
  LinePlot d("Leave-one-out: change of fTc", "left-out station", "mm");
  d.add(Series{x, loo, palette::kPurple, "translation change mm", SeriesStyle::kLineAndMarkers});
  save_panels({a, b, c, d}, 2, path, 1200, 900, "Hand-eye calibration: stations");
}

}  // namespace humanpt::handeye
