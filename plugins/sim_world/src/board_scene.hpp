#pragma once
// Private to the sim_world plugin: the component `board`, a calibration board fixed in the simulated cell seen by
// a plain camera on the flange (the live hand-eye calibration on a board: calibrate-handeye --config with
// `cell_calibration.board`, core/cell_calibration/board_target.hpp). Before each grab the host says where the
// camera is (^W T_C: the flange pose times the mount as built); the board is rendered through the camera of
// `cell_calibration.board.camera` (humanpt_board_render: area-sampled through the lens, blurred, noised), so the
// camera model the calibration uses is the one that renders (the intrinsics known exactly).
//
// Config:
//   cell_calibration: {board: {kind, cols, rows, square_mm, pitch_mm, camera}}   # what is rendered
//   image_source:
//     board_pose: [x, y, z, yaw, pitch, roll]   # ^W T_T, the board's centre frame as built (required), mm / deg
//     blur_sigma_px: 0.8     # Gaussian blur, px (0: none)
//     noise_sigma: 2.0       # image noise, grey levels (0: none)
//     seed: 1                # the noise's; frame k is rendered with its own
// Frames (board_target.hpp): W world, C camera, B the board (first feature point), T its centre frame.
#include <humanpt/cell_calibration/board_target.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/psvs/board_render.hpp>

namespace humanpt::sim {

class BoardSceneSource final : public ImageSource, public SimulatedScene {
 public:
  /// @throws ConfigError naming the key (cell_calibration.board, image_source).
  explicit BoardSceneSource(const ComponentContext& ctx);

  /// Renders the board as the camera sees it from the last set_camera(). Error (last_error() says why) when the
  /// board is not wholly in front of the camera; a board partly outside the image is rendered as it is.
  GrabStatus grab(Frame& frame) override;
  std::string last_error() const override { return error_; }
  SimulatedScene* simulated_scene() override { return this; }

  void set_camera(const Pose& wTc, double t_s) override;
  /// wTg and wTp: the board's centre frame ^W T_T; visible: every feature point inside the image (all three).
  SceneTruth truth() const override { return truth_; }
  bool finished() const override { return false; }
  std::vector<Vec3> ideal_path() const override { return {}; }
  /// The board's centre frame ^W T_T (the stations' target when the config gives no cell_calibration.target).
  Pose initial_tob() const override { return wTt_; }

 private:
  BoardPattern pattern_;
  BoardCamera camera_;
  BoardRenderOptions render_;
  Pose wTt_ = Pose::Identity(), tTb_ = Pose::Identity(), wTc_ = Pose::Identity();
  double t_s_ = 0;
  std::uint64_t index_ = 0;
  SceneTruth truth_;
  std::string error_;
};

}  // namespace humanpt::sim
