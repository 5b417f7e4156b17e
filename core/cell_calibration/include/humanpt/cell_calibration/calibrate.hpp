#pragma once
// The two procedures behind `humanpt calibrate-cell` and `humanpt check-cell`, from a config to a result
// (the commands only parse options and print; the benchmark and the tests call these too):
//   calibrate: stations generated around the TOB -> acquisition on the robot -> degenerate sets refused ->
//              ViSP's closed-form hand-eye start -> the bundle adjustment with SDs;
//   check:     a short station set -> check_cell against a calibration (its folder's reference.yaml).
#include <humanpt/cell_calibration/acquisition.hpp>
#include <humanpt/cell_calibration/bundle.hpp>
#include <humanpt/cell_calibration/campaign.hpp>
#include <humanpt/cell_calibration/cell_config.hpp>
#include <humanpt/cell_calibration/check.hpp>
#include <humanpt/cell_calibration/stations.hpp>
#include <humanpt/config.hpp>
#include <humanpt/tob_layout.hpp>

#include <functional>
#include <optional>
#include <string>

namespace humanpt::cellcal {

/// The simulated cell as built (from `cell_calibration.truth` and the scene): for the report's errors.
struct SimTruth {
  PsvsParams psvs;
  TobLayout layout;
  Pose fTc = Pose::Identity();
  Pose wTg = Pose::Identity();
};

struct RunOptions {
  std::optional<int> stations;   ///< overrides cell_calibration.stations.count (calibrate) / check_stations (check)
  bool handle_signals = true;
  std::function<void(const StationCapture&)> on_station;  ///< progress
};

struct CalibrationRun {
  StationSpec spec;
  StationSet stations;
  AcquisitionResult acquisition;
  Campaign campaign;
  SpreadCheck spread;
  /// Why no calibration was computed ("" when it was): the acquisition ended early, too few complete
  /// stations, a degenerate set (check_spread), ViSP's start failing.
  std::string refusal;
  CellEstimate nominal;   ///< the config's psvs, cell.fTc and the sources where the nominal layout puts them
  TobLayout nominal_layout;  ///< the config's `tob`
  CellEstimate start;     ///< ViSP's hand-eye start
  BundleResult fit;
  bool fitted = false;
  std::optional<SimTruth> truth;
  /// The config's psvs came from calibrate-psvs with its SDs (cell_config.hpp): the cross-check weighs by both.
  std::optional<BoardPsvsSd> board_psvs_sd;
  std::optional<HandEyeSd> hand_eye_sd;  ///< the config's cell came from calibrate-handeye with its SDs
  /// 0 calibrated; the acquisition's exit code when it failed (3 fault, 4 refused, 128 + signal); 3 when
  /// the stations do not determine the cell.
  int exit_code = 0;
};

/// @throws ConfigError / PluginError / InputError (an unreachable station set) before anything moves.
CalibrationRun run_calibration(const Config& config, const RunOptions& options = {});

/// A calibration as check-cell reads it back (DIR/reference.yaml).
struct CellReference {
  CellEstimate cell;
  double sigma_px = 0;       ///< the calibration's residual SD (0: unknown, the threshold's floor applies)
  bool tob_known = true;     ///< false: the config's own PSVS and ^F T_C, no TOB in W (check_cell refits it)
  std::string file;          ///< where it came from, for messages
};

struct CheckRun {
  StationSet stations;
  AcquisitionResult acquisition;
  Campaign campaign;
  std::optional<CheckResult> check;
  std::string refusal;
  int exit_code = 0;  ///< 0 no drift, 1 drift, else as CalibrationRun::exit_code
};

/// @throws like run_calibration; check_cell's refusal (too few complete stations) is CheckRun::refusal.
CheckRun run_check(const Config& config, const CellReference& reference, const CheckThresholds& thresholds,
                   const RunOptions& options = {});

}  // namespace humanpt::cellcal
