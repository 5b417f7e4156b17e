#pragma once
// A calibration board as the live hand-eye calibration's target (`humanpt calibrate-handeye --config F` with a
// `cell_calibration.board` section), instead of the TOB: the board fixed in the cell and a plain camera on the
// flange (one view, one lens: what calib::CameraModel expresses). The config section:
//
//   cell_calibration:
//     board: {kind: squares, cols: 7, rows: 5, square_mm: 20, pitch_mm: 30, camera: board_camera.yaml}
//     target: [x, y, z, yaw, pitch, roll]   # the board's rough pose in W: its centre frame (below)
//
// kind chessboard | circles | squares with cols, rows, square_mm, pitch_mm as calibrate-camera's options
// (calib::BoardSpec); camera a camera.yaml (OpenCV) or camera.xml (ViSP) file, relative to the config's folder,
// or `psvs_right`: the PSVS on the flange with its left light path covered, so that only the right virtual
// camera sees the board (the config's `psvs` section is its model: the lens about the real camera's centre,
// then the right view's pinhole au av u0R v0R, its optical centre PsvsModel::right_centre() in C).
//
// Frames: B the board frame (calib::BoardSpec: origin at the first feature point, x along a row, y down the
// columns, z into the board: the printed face looks along -z); T the board's centre frame, B moved to the
// middle of the feature points, the stations' target (stations.hpp: the camera looks along +z_T). mm.
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {
class Config;
}

namespace humanpt::cellcal {

struct BoardTarget {
  calib::BoardSpec board;
  std::string camera_file;    ///< as resolved against the config's folder ("psvs_right": the PSVS's right view)
  calib::CameraModel camera;  ///< read from camera_file; psvs_right: the right view's pinhole (no lens)
  /// psvs_right: the PSVS model; the corners are found through `lens` and moved to ideal pixels (view_px)
  std::optional<PsvsParams> psvs;
  calib::CameraModel lens;        ///< the image's lens as a camera model (psvs: au av u0 v0 and the distortion)
  Vec3 view_centre_mm = Vec3::Zero();  ///< the camera model's optical centre in C (psvs: right_centre())

  /// A found corner in the camera model's pixels: the PSVS lens removed (psvs_right), else as measured.
  Vec2 view_px(const Vec2& measured_px) const;
  /// ^C T_V: the camera model's frame V (its optical centre, C's axes) in C.
  Pose cTv() const;

  /// `cell_calibration.board`, or nullopt when the section has no `board` key (the TOB is the target).
  /// @throws ConfigError "file:line: cell_calibration.board.key: expected ..." for a missing, unknown or bad
  ///         key, and for a camera file that cannot be read (with that file's own message).
  static std::optional<BoardTarget> from_config(const Config& config);

  /// ^T T_B: the board frame in its centre frame (a translation in the board's plane).
  Pose tTb() const;
  /// The feature points in B (BoardSpec::object_points), mm.
  std::vector<Vec3> points_b_mm() const;
  /// The board's turns about its centre (its normal) that map its feature points onto themselves: the half
  /// turn, and the quarter turns when the pattern is square (cols == rows). Each is a permutation: point k
  /// lands on point turn[k]. A detector that cannot tell the board from itself turned returns its points in
  /// one of these orders (the 180 deg ambiguity of a chessboard, for example).
  std::vector<std::vector<int>> turns() const;
};

}  // namespace humanpt::cellcal
