#pragma once
// The board options of every command that takes a calibration board (calibrate-camera, calibrate-psvs,
// calibrate-handeye, psvs_render --board): one set of names and help texts, one strict reading
// (calib::board_from_options).
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/errors.hpp>

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>

namespace humanpt::cli {

/// The options' words as given (empty: not given; pitch_mm only for squares).
struct BoardWords {
  std::string kind = "chessboard", cols, rows, square_mm, pitch_mm;
};

/// Adds --board --cols --rows --square-mm --pitch-mm to `app`; `kind_help` is --board's text.
inline void add_board_options(CLI::App& app, BoardWords& w,
                              const std::string& kind_help = "chessboard | circles | squares (the paper's square grid)") {
  app.add_option("--board", w.kind, kind_help);
  app.add_option("--cols", w.cols, "inner corners per row (chessboard), discs or squares per row");
  app.add_option("--rows", w.rows, "inner corners per column, discs or squares per column");
  app.add_option("--square-mm", w.square_mm, "square side (chessboard, squares) or disc spacing (circles), mm");
  app.add_option("--pitch-mm", w.pitch_mm, "squares: centre-to-centre pitch of the squares, mm");
}

/// The board the words give. @throws InputError "<command>: <option>: expected ..." (exit 2; without the
/// command's name when `command` is empty).
inline calib::BoardSpec board_spec(const BoardWords& w, const std::string& command) {
  try {
    return calib::board_from_options(w.kind, w.cols, w.rows, w.square_mm, w.pitch_mm);
  } catch (const std::invalid_argument& e) {
    throw InputError(command.empty() ? std::string(e.what()) : command + ": " + e.what());
  }
}

}  // namespace humanpt::cli
