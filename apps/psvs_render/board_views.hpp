#pragma once
// psvs_render's board mode: calibration boards rendered through the config's PSVS virtual cameras (one light
// path at a time, as calibrate-psvs takes them), with the truth written beside them, so that calibrate-camera,
// calibrate-psvs and any other tool can be scored on images it has never seen.
#include <humanpt/psvs/board_render.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <cstdint>
#include <string>

namespace humanpt::render_tool {

enum class BoardViews { pairs, right, left };

struct BoardRun {
  BoardPattern pattern;
  BoardViews views = BoardViews::pairs;
  int count = 16;               ///< views (pairs: pairs)
  double distance_mm = 600;     ///< the board centre's depth, +-15 %
  double blur_px = 0.8;         ///< Gaussian blur sigma
  double noise_sigma = 2;       ///< grey levels
  std::uint64_t seed = 1;
};

/// @throws std::invalid_argument for a word other than pairs, right, left (naming --views).
BoardViews board_views_from_string(const std::string& word);

/// Renders `run.count` views into `out_dir`: right_NNN.png and/or left_NNN.png (the n-th right and left image
/// show the board at the same pose) and boards_truth.json: the board, each virtual camera (intrinsics, lens
/// and its centre, optical centre and axes in C), and per view the board's pose ^C T_B (mm) and every
/// feature point's pixel in each image. Each pose is drawn until the whole board is inside every rendered
/// view (tilts 15-45 deg in turning directions, rolls +-25 deg, board centres spread over the image).
/// Every file is written whole or not at all. Progress goes to stderr.
/// @throws InputError for a file that cannot be written, std::invalid_argument when no pose keeps the board
/// inside (a board too large for the distance).
void render_board_views(const PsvsModel& model, const BoardRun& run, const std::string& out_dir);

}  // namespace humanpt::render_tool
