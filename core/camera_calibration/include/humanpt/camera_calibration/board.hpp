#pragma once
// Calibration boards: their geometry (feature points in the board frame) and their detection in an image.
// Board frame B: origin at the first feature point, x along a row (cols), y down the columns (rows), z into
// the board (the printed face looks along -z), millimetres.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <string>
#include <vector>

namespace humanpt::calib {

enum class BoardKind { chessboard, circles, squares };

/// Parses "chessboard" | "circles" | "squares". @throws std::invalid_argument naming the accepted words.
BoardKind parse_board_kind(const std::string& word);
const char* to_string(BoardKind kind);

/// A board as the `calibrate-camera` options give it.
///  - chessboard: cols x rows inner corners, square_mm the square side;
///  - circles: symmetric grid of cols x rows discs, square_mm the centre spacing;
///  - squares (the paper's pattern): cols x rows separate dark squares of side square_mm, centre pitch pitch_mm
///    (> square_mm); 4 corners per square.
struct BoardSpec {
  BoardKind kind = BoardKind::chessboard;
  int cols = 9, rows = 6;
  double square_mm = 25.0;
  double pitch_mm = 0.0;  ///< squares only

  /// @throws std::invalid_argument naming the option and the valid range.
  void validate() const;
  /// Number of feature points one detection returns.
  int point_count() const;
  /// The feature points in B (z = 0), in detection order: row-major for chessboards and circle grids;
  /// for squares, square by square row-major, each square's corners at (0,0), (s,0), (s,s), (0,s) from
  /// its top-left corner at (i * pitch, j * pitch).
  std::vector<cv::Point3f> object_points() const;
};

/// The board from command-line words (--board, --cols, --rows, --square-mm, --pitch-mm; pitch empty unless
/// squares), strictly parsed and validated. @throws std::invalid_argument naming the option and what it expects.
BoardSpec board_from_options(const std::string& board, const std::string& cols, const std::string& rows,
                             const std::string& square_mm, const std::string& pitch_mm);
/// Strict number of an option's text. @throws std::invalid_argument naming the option.
double parse_option_number(const std::string& option, const std::string& text, bool integer);

/// One image's detection. `found` false: `reason` says why (no pattern, wrong count, ...).
struct BoardDetection {
  bool found = false;
  std::string reason;
  std::vector<cv::Point2f> image_px;  ///< in the order of BoardSpec::object_points(), pixel centres at integers
};

/// Refines a chessboard's inner corners (cols x rows, row-major as found, px) in place with cornerSubPix,
/// each corner in its own window: half-size `window_factor` x the perpendicular distance from the corner to
/// the next parallel grid lines (through its neighbours), 2 to `max_half_px`. A window that reaches the next
/// lines biases the corner; one much smaller than the squares is noisier (docs/calibration.md).
void refine_chessboard_corners(const cv::Mat& grey, int cols, int rows, std::vector<cv::Point2f>& corners,
                               double window_factor = 0.35, int max_half_px = 11);
/// The half window refine_chessboard_corners gives corner `index`.
int chessboard_window_half_px(const std::vector<cv::Point2f>& corners, int cols, int rows, int index,
                              double window_factor = 0.35, int max_half_px = 11);

/// Finds the board in a grey (CV_8UC1) image. Chessboards: found by findChessboardCornersSB (falling back to
/// findChessboardCorners), every corner then refined by refine_chessboard_corners; circle grids: findCirclesGrid (dark discs, then light discs on the
/// inverted image); squares: the paper's template detector (square_grid.hpp).
BoardDetection detect_board(const cv::Mat& grey, const BoardSpec& spec);

}  // namespace humanpt::calib
