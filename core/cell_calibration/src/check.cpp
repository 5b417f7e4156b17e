#include <humanpt/cell_calibration/check.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace humanpt::cellcal {

namespace {
std::string f3(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
}  // namespace

CheckResult check_cell(const std::vector<StationObservation>& stations, const CellEstimate& reference_in,
                       double reference_sigma_px, const CheckThresholds& t, bool tob_known) {
  int complete = 0;
  for (const auto& s : stations) {
    int labelled = 0;
    for (const auto& p : s.pairs) labelled += p.label != SourceLabel::Unknown;
    complete += labelled == 3;
  }
  if (complete < 3)
    throw std::invalid_argument("check-cell: only " + std::to_string(complete) +
                                " station(s) saw all three sources; at least 3 are needed");
  CellEstimate reference = reference_in;
  if (!tob_known) {  // the sources where the stations see them, through the reference PSVS and mount
    const PsvsModel model(reference.psvs);
    std::array<Vec3, 3> sum{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    std::array<int, 3> n{0, 0, 0};
    for (const auto& s : stations)
      for (const auto& p : s.pairs)
        if (p.label != SourceLabel::Unknown)
          if (const auto c = model.triangulate_ml(StereoPoint{p.right_px, p.left_px})) {
            sum[static_cast<int>(p.label)] += s.wTf * reference.fTc * *c;
            ++n[static_cast<int>(p.label)];
          }
    for (int i = 0; i < 3; ++i) reference.wP_mm[i] = sum[i] / std::max(1, n[i]);
  }
  CheckResult r;
  r.max_rms_px = std::max(t.rms_factor * reference_sigma_px, t.min_rms_px);
  r.stations = station_residuals(stations, reference, &r.rms_px);

  BundleOptions tob_only;
  tob_only.free_psvs = false;
  tob_only.free_fTc = false;
  const BundleResult refit = adjust_cell(stations, reference, tob_only);
  r.tob_free_rms_px = refit.rms_px;
  const Pose g0 = reference.wTg(), g1 = refit.estimate.wTg();
  r.tob_shift_mm = (g1.translation() - g0.translation()).norm();
  r.tob_shift_deg = rotation_angle_deg(g1.linear(), g0.linear());

  if (!tob_known) {
    r.rms_px = refit.rms_px;
    r.stations = station_residuals(stations, refit.estimate);
    r.tob_shift_mm = r.tob_shift_deg = 0;
  }
  r.drifted = !(r.rms_px <= r.max_rms_px);
  const std::string figures = "RMS " + f3(r.rms_px) + " px against at most " + f3(r.max_rms_px) + " px" +
                              (tob_known ? "" : " (TOB refitted: no calibration to compare its place with)");
  if (!r.drifted) {
    r.verdict = "no drift: " + figures;
  } else if (tob_known && refit.rms_px <= r.max_rms_px) {
    r.verdict = "DRIFT: " + figures + "; with the TOB refitted alone " + f3(refit.rms_px) + " px, TOB moved by " +
                f3(r.tob_shift_mm) + " mm / " + f3(r.tob_shift_deg) +
                " deg: the TOB (or the robot's base) moved, the PSVS and its mount look unchanged";
  } else {
    r.verdict = "DRIFT: " + figures + (tob_known ? "; still " + f3(refit.rms_px) + " px with the TOB refitted alone" : "") +
                ": the PSVS (a mirror, the lens) or the camera's mount ^F T_C changed: "
                "recalibrate (calibrate-cell)";
  }
  return r;
}

}  // namespace humanpt::cellcal
