#pragma once
// The `cell_calibration` config section (calibrate-cell, check-cell, and the live hand-eye), and the
// components of a calibration run built from a config:
//
//   cell_calibration:
//     stations: {count: 15, dz_mm: 600, tilt_deg: 20, ...}   # StationSpec
//     check_stations: 5            # check-cell's short set (same spread, fewer stations)
//     target: [x, y, z, yaw, pitch, roll]   # the TOB's rough pose in W, mm/deg (a real cell; the
//                                           # simulator's default is world.state)
//     settle_s: 0.3  frames: 1  arrive_mm: 0.2 ...           # AcquisitionOptions
//     huber_px: auto               # the bundle adjustment's robust loss scale (px, 0: none)
//     board: {kind, cols, rows, square_mm, pitch_mm, camera}   # the live hand-eye on a board instead of the
//                                  # TOB (board_target.hpp; read by BoardTarget::from_config)
//     truth:                       # simulator only: the cell as built, which the calibration must find
//       psvs: {b: 100.25, u0L: 647.1}       # keys replacing those of `psvs` for the rendering
//       tob: {sources: {A: [...], B: [...], C: [...]}}   # replacing those of `tob` for the rendering
//       fTc: [x, y, z, yaw, pitch, roll]    # the camera mount the simulated scene is told
//
// The nominal `psvs`, `tob` and `cell.fTc` are what the detector and the pose estimator use and what the
// bundle adjustment starts from.
#include <humanpt/cell_calibration/acquisition.hpp>
#include <humanpt/cell_calibration/stations.hpp>
#include <humanpt/config.hpp>
#include <humanpt/session/session.hpp>

#include <optional>

namespace humanpt::cellcal {

struct CellCalibrationConfig {
  StationSpec stations;
  int check_stations = 5;
  std::optional<Pose> target;       ///< `target`, ^W T_G nominal
  AcquisitionOptions acquisition;
  double huber_px = -1;             ///< `huber_px`: px, 0 none, auto (-1): 3 x the residuals' robust SD
  std::optional<Pose> truth_fTc;    ///< `truth.fTc` (simulator)
  bool has_truth_sections = false;  ///< `truth.psvs` or `truth.tob` present

  /// @throws ConfigError naming file, line and key.
  static CellCalibrationConfig from_config(const Config& config);
};

/// The config the simulated scene renders from: `psvs` and `tob` with `cell_calibration.truth`'s keys
/// replacing theirs (the same config when there is no truth section). A `psvs: {from: FILE}` is replaced by
/// FILE's numbers first. @throws ConfigError.
Config truth_config(const Config& config);

/// The SDs of a board-based PSVS calibration: when the config's `psvs` is `{from: FILE}` and FILE is
/// calibrate-psvs's psvs.yaml with its `psvs_sd` section, the SDs of the numbers the config then holds
/// (px, mm). calibrate-cell's cross-check weighs the difference by both calibrations' SDs with them.
struct BoardPsvsSd {
  std::string file;
  double au = 0, av = 0, u0R = 0, v0R = 0, u0L = 0, v0L = 0, b_mm = 0;
};
/// nullopt when the psvs section holds the numbers itself or FILE has no `psvs_sd`.
/// @throws ConfigError naming FILE, line and key for a `psvs_sd` whose values are not positive numbers.
std::optional<BoardPsvsSd> board_psvs_sd(const Config& config);

/// The same for ^F T_C: when the config's `cell` is `{from: FILE}` and FILE is calibrate-handeye's
/// hand_eye.yaml with `cell_sd.fTc_flange`, the SDs along and about F's axes (mm, deg).
struct HandEyeSd {
  std::string file;
  Vec3 t_mm = Vec3::Zero(), r_deg = Vec3::Zero();
};
/// @throws ConfigError naming FILE, line and key for a `cell_sd` that is not 6 positive numbers.
std::optional<HandEyeSd> hand_eye_sd(const Config& config);

/// The four components: robot, detector and estimator from the config, the image source from
/// truth_config(config) (the scene as built). @throws ConfigError / PluginError / InputError.
SessionParts make_parts(const Config& config);

/// The TOB's nominal pose in W: `cell_calibration.target`, else the simulated scene's initial TOB.
/// @throws ConfigError when neither exists (a real cell must give `target`).
Pose nominal_target(const Config& config, const CellCalibrationConfig& cc, SessionParts& parts);

}  // namespace humanpt::cellcal
