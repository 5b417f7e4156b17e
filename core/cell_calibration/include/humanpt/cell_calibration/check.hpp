#pragma once
// check-cell: has the cell drifted since it was calibrated? A short station set is taken and the blob
// centres are compared with what the calibration predicts, everything held fixed (PSVS, ^F T_C and the
// TOB's sources in W). Anything that moved - the camera on the flange, a mirror, the TOB in the cell, the
// robot's zero - shows as residuals larger than the calibration's own noise.
//
// Verdict: drifted when the RMS residual over every image coordinate exceeds
//     max_rms_px = max(rms_factor x the calibration's residual SD, min_rms_px)
// (defaults 3 x and 0.25 px; at dz = 600 mm and au = 1400 px, 0.25 px is about 0.1 mm sideways). The
// TOB is then refitted alone (sources free) to tell "the TOB moved" (its residuals fall back to the noise
// and it sits elsewhere) from "the PSVS or its mount changed" (they do not).
#include <humanpt/cell_calibration/bundle.hpp>

#include <string>
#include <vector>

namespace humanpt::cellcal {

struct CheckThresholds {
  double rms_factor = 3.0;
  double min_rms_px = 0.25;
};

struct CheckResult {
  bool drifted = false;
  std::string verdict;             ///< one line: "no drift: ...", or "DRIFT: ..." with the likely cause
  double max_rms_px = 0;           ///< the threshold applied
  double rms_px = 0;               ///< everything fixed at the calibration
  double tob_free_rms_px = 0;      ///< after refitting the TOB's sources alone
  double tob_shift_mm = 0, tob_shift_deg = 0;  ///< refitted ^W T_G against the calibrated one
  std::vector<StationResidual> stations;       ///< everything fixed
};

/// @param reference the calibration; @param reference_sigma_px its residual SD (BundleResult::sigma_px).
/// @param tob_known false when the reference has no TOB in W (a config's own PSVS and ^F T_C, no
///        calibration folder): the TOB is then always refitted and the verdict is on that fit's RMS.
/// @throws std::invalid_argument when the stations give fewer than 3 complete views of the TOB.
CheckResult check_cell(const std::vector<StationObservation>& stations, const CellEstimate& reference,
                       double reference_sigma_px, const CheckThresholds& thresholds = {}, bool tob_known = true);

}  // namespace humanpt::cellcal
