#pragma once
// The live hand-eye calibration on a board (calibrate-handeye --config with `cell_calibration.board`,
// board_target.hpp): stations generated around the board's rough pose, the arm moved through them by the
// acquisition (acquisition.hpp: the robot stopped on every exit), a frame of the flange camera captured at
// each settled station, and the board found in it through the camera's lens
// (handeye::detect_board_through_lens). The result is the hand-eye solver's pixel stations (the offline mode's
// input); a station whose frame does not show the whole board is listed as refused with the reason, and the
// others go on.
//
// The image source is a plain camera on the flange: on a real cell psvs_camera:camera (frames of the camera
// file's size), in simulation sim_world:board (the board rendered through the camera file). The PSVS's complex
// image superimposes two views of the board and is not usable here.
//
// Frames: W world (robot base), F flange, C the flange camera, B the board, T its centre frame. mm.
#include <humanpt/cell_calibration/acquisition.hpp>
#include <humanpt/cell_calibration/board_target.hpp>
#include <humanpt/cell_calibration/calibrate.hpp>
#include <humanpt/cell_calibration/stations.hpp>
#include <humanpt/config.hpp>
#include <humanpt/handeye/report.hpp>
#include <humanpt/handeye/solver.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt::cellcal {

/// The solver's input from an acquisition.
struct BoardStations {
  std::vector<handeye::Station> stations;       ///< named "station-K" (K from 1), corners in the board's order
  std::vector<int> station_index;               ///< in the station list, per station
  std::vector<handeye::RefusedInput> refused;   ///< stations without the board (or not reached), with the reason
  int turned = 0;  ///< detections that came in a turned order and were put back (see board_stations)
};

/// Finds the board in every captured frame of `acquisition` (frames without detections: a board acquisition).
/// Corners of a station's frames are averaged (the arm is still between them). The detectors cannot tell the
/// board from itself turned by 180 deg (or by 90 deg, a square pattern: BoardTarget::turns); each detection is
/// compared with where the nominal ^F T_C and ^W T_T put the corners, and the order that fits best is taken
/// (right unless the nominal values are off by about 90 deg, 45 deg for a square pattern). Refused: a station
/// not reached or not captured (its problem), a frame of another size than the camera's, the board not found
/// in any of its frames (the detector's reason).
BoardStations board_stations(const AcquisitionResult& acquisition, const BoardTarget& target, const Pose& wTt_nominal,
                             const Pose& fTc_nominal);

/// Writes each captured station's first frame and its flange pose as the offline mode reads them, into `dir`
/// (created): station-K.png and pose_fPe_K.yaml (ViSP's vpPoseVector: ^W T_F in metres and theta-u), K from 1,
/// refused stations included (to look at). `calibrate-handeye --camera CAM --board ... --images
/// dir/station-*.png --poses dir/pose_fPe_*.yaml` then redoes the calibration offline (without the order check
/// against the nominal pose: board_stations). Every file atomically.
/// @return the paths written. @throws InputError naming the file that could not be written.
std::vector<std::string> write_station_files(const std::string& dir, const AcquisitionResult& acquisition);

struct BoardRun {
  BoardTarget target;
  StationSet stations;
  AcquisitionResult acquisition;
  BoardStations observed;
  Pose fTc_nominal = Pose::Identity();   ///< `cell.fTc`
  Pose wTt_nominal = Pose::Identity();   ///< `cell_calibration.target`, or the simulated board's centre
  std::optional<Pose> truth_fTc;         ///< simulator: `cell_calibration.truth.fTc` (else `cell.fTc`)
  /// 0 acquired; the acquisition's exit code when it ended early (3 fault, 4 refused, 128 + signal).
  int exit_code = 0;
  std::string refusal;                   ///< why it ended early ("" when it completed)
};

/// The robot and the image source of the config's `plugins` (no detector, no pose estimator: the board is
/// found by board_stations). @throws ConfigError / PluginError / InputError.
SessionParts make_board_parts(const Config& config);

/// The board's rough pose ^W T_T: `cell_calibration.target`, else the simulated scene's board (parts.source's).
/// @throws ConfigError naming cell_calibration.target when neither (a real camera's run needs it).
Pose board_target_pose(const Config& config, SessionParts& parts);

/// Stations around the board, the acquisition, board_stations. `config` must have `cell_calibration.board`.
/// @throws ConfigError (a bad or missing key, no `board`), PluginError, InputError (no arm kinematics, an
///         unreachable station set) before anything moves.
BoardRun run_board_acquisition(const Config& config, const RunOptions& options = {});
/// The same on given parts (make_board_parts's, or wrapped: the tests put a hand in front of the board).
BoardRun run_board_acquisition(const Config& config, SessionParts parts, const RunOptions& options);

}  // namespace humanpt::cellcal
