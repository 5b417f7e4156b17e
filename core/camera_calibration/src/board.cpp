// Board geometry and the detection dispatch (OpenCV's detectors for chessboards and circle grids).
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/square_grid.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanpt::calib {

BoardKind parse_board_kind(const std::string& word) {
  if (word == "chessboard") return BoardKind::chessboard;
  if (word == "circles") return BoardKind::circles;
  if (word == "squares") return BoardKind::squares;
  throw std::invalid_argument("--board: expected chessboard, circles or squares, got '" + word + "'");
}

const char* to_string(BoardKind kind) {
  switch (kind) {
    case BoardKind::chessboard: return "chessboard";
    case BoardKind::circles: return "circles";
    case BoardKind::squares: return "squares";
  }
  return "?";
}

void BoardSpec::validate() const {
  const int min_count = kind == BoardKind::squares ? 1 : 2;
  if (cols < min_count || rows < min_count || cols > 200 || rows > 200)
    throw std::invalid_argument("--cols/--rows: expected " + std::to_string(min_count) + " to 200, got " +
                                std::to_string(cols) + " x " + std::to_string(rows));
  if (kind == BoardKind::squares && cols * rows < 2)
    throw std::invalid_argument("--cols/--rows: a square grid needs at least two squares");
  if (!(std::isfinite(square_mm) && square_mm > 0))
    throw std::invalid_argument("--square-mm: expected a positive length in mm");
  if (kind == BoardKind::squares && !(std::isfinite(pitch_mm) && pitch_mm > square_mm))
    throw std::invalid_argument("--pitch-mm: the square grid needs a centre pitch larger than --square-mm");
}

double parse_option_number(const std::string& option, const std::string& text, bool integer) {
  if (text.empty()) throw std::invalid_argument(option + ": required");
  std::size_t used = 0;
  double v = 0;
  try {
    v = integer ? double(std::stoi(text, &used)) : std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v))
    throw std::invalid_argument(option + ": expected " + (integer ? "an integer" : "a number") + ", got '" + text + "'");
  return v;
}

BoardSpec board_from_options(const std::string& board, const std::string& cols, const std::string& rows,
                             const std::string& square_mm, const std::string& pitch_mm) {
  BoardSpec s;
  s.kind = parse_board_kind(board);
  s.cols = int(parse_option_number("--cols", cols, true));
  s.rows = int(parse_option_number("--rows", rows, true));
  s.square_mm = parse_option_number("--square-mm", square_mm, false);
  if (s.kind == BoardKind::squares) s.pitch_mm = parse_option_number("--pitch-mm", pitch_mm, false);
  else if (!pitch_mm.empty()) throw std::invalid_argument("--pitch-mm: only for --board squares");
  s.validate();
  return s;
}

int BoardSpec::point_count() const { return kind == BoardKind::squares ? 4 * cols * rows : cols * rows; }

std::vector<cv::Point3f> BoardSpec::object_points() const {
  std::vector<cv::Point3f> pts;
  pts.reserve(size_t(point_count()));
  if (kind != BoardKind::squares) {
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < cols; ++i) pts.emplace_back(float(i * square_mm), float(j * square_mm), 0.f);
    return pts;
  }
  const double s = square_mm;
  const double off[4][2] = {{0, 0}, {s, 0}, {s, s}, {0, s}};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      for (const auto& o : off)
        pts.emplace_back(float(i * pitch_mm + o[0]), float(j * pitch_mm + o[1]), 0.f);
  return pts;
}

int chessboard_window_half_px(const std::vector<cv::Point2f>& corners, int cols, int rows, int index,
                              double window_factor, int max_half_px) {
  const int i = index % cols, j = index / cols;
  auto at = [&](int a, int b) { return cv::Point2d(corners[size_t(b * cols + a)]); };
  auto unit = [](cv::Point2d p) { return p * (1.0 / std::max(1e-9, std::hypot(p.x, p.y))); };
  // The grid lines through this corner (directions from the neighbours, one-sided at the border) ...
  const cv::Point2d u = unit(at(std::min(i + 1, cols - 1), j) - at(std::max(i - 1, 0), j));
  const cv::Point2d v = unit(at(i, std::min(j + 1, rows - 1)) - at(i, std::max(j - 1, 0)));
  auto cross = [](cv::Point2d a, cv::Point2d b) { return std::abs(a.x * b.y - a.y * b.x); };
  // ... and how far the next parallel lines are (through the neighbouring corners), perpendicularly.
  double d = 1e9;
  const cv::Point2d c = at(i, j);
  for (int dj : {-1, 1})
    if (j + dj >= 0 && j + dj < rows) d = std::min(d, cross(u, at(i, j + dj) - c));
  for (int di : {-1, 1})
    if (i + di >= 0 && i + di < cols) d = std::min(d, cross(v, at(i + di, j) - c));
  return std::clamp(int(window_factor * d), 2, max_half_px);
}

void refine_chessboard_corners(const cv::Mat& grey, int cols, int rows, std::vector<cv::Point2f>& corners,
                               double window_factor, int max_half_px) {
  if (int(corners.size()) != cols * rows || cols < 2 || rows < 2) return;
  const std::vector<cv::Point2f> found = corners;
  std::vector<std::vector<int>> by_half(size_t(max_half_px) + 1);
  for (int k = 0; k < cols * rows; ++k)
    by_half[size_t(chessboard_window_half_px(found, cols, rows, k, window_factor, max_half_px))].push_back(k);
  for (size_t h = 2; h < by_half.size(); ++h) {
    if (by_half[h].empty()) continue;
    std::vector<cv::Point2f> pts;
    for (int k : by_half[h]) pts.push_back(found[size_t(k)]);
    cv::cornerSubPix(grey, pts, cv::Size(int(h), int(h)), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.0001));
    for (size_t n = 0; n < pts.size(); ++n) corners[size_t(by_half[h][n])] = pts[n];
  }
}

namespace {

BoardDetection detect_chessboard(const cv::Mat& grey, const BoardSpec& spec) {
  BoardDetection d;
  const cv::Size size(spec.cols, spec.rows);
  std::vector<cv::Point2f> corners;
  // Found and ordered by the sector-based detector (the more robust finder), then every corner refined by
  // cornerSubPix in a window fitted to its own squares: on rendered truth that is 2-4x closer than SB's own
  // sub-pixel corners at tilts of 45-60 deg, whose bias moves fx (docs/calibration.md, bench_calibration corners).
  d.found = cv::findChessboardCornersSB(grey, size, corners, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE) ||
            cv::findChessboardCorners(grey, size, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  if (!d.found) {
    d.reason = "no " + std::to_string(spec.cols) + " x " + std::to_string(spec.rows) + " chessboard found";
    return d;
  }
  refine_chessboard_corners(grey, spec.cols, spec.rows, corners);
  d.image_px = std::move(corners);
  return d;
}

BoardDetection detect_circles(const cv::Mat& grey, const BoardSpec& spec) {
  BoardDetection d;
  const cv::Size size(spec.cols, spec.rows);
  cv::SimpleBlobDetector::Params p;
  p.minArea = 10;
  p.maxArea = float(grey.total()) / (2.0f * float(spec.cols * spec.rows));
  p.minDistBetweenBlobs = 3;
  p.filterByConvexity = false;
  p.filterByInertia = true;
  p.minInertiaRatio = 0.2f;  // discs seen at up to ~75 deg
  const auto blobs = cv::SimpleBlobDetector::create(p);
  std::vector<cv::Point2f> centres;
  // Dark discs on a light board first; light discs (on a dark board) on the inverted image.
  bool found = cv::findCirclesGrid(grey, size, centres, cv::CALIB_CB_SYMMETRIC_GRID, blobs);
  if (!found) {
    cv::Mat inverted = 255 - grey;
    found = cv::findCirclesGrid(inverted, size, centres, cv::CALIB_CB_SYMMETRIC_GRID, blobs);
  }
  if (!found) {
    d.reason = "no " + std::to_string(spec.cols) + " x " + std::to_string(spec.rows) + " circle grid found";
    return d;
  }
  d.found = true;
  d.image_px = std::move(centres);
  return d;
}

}  // namespace

BoardDetection detect_board(const cv::Mat& grey, const BoardSpec& spec) {
  if (grey.empty() || grey.type() != CV_8UC1) {
    BoardDetection d;
    d.reason = "not a grey 8-bit image";
    return d;
  }
  switch (spec.kind) {
    case BoardKind::chessboard: return detect_chessboard(grey, spec);
    case BoardKind::circles: return detect_circles(grey, spec);
    case BoardKind::squares: {
      SquareGridOptions o;
      o.cols = spec.cols, o.rows = spec.rows, o.pitch_over_side = spec.pitch_mm / spec.square_mm;
      const SquareGridResult r = detect_square_grid(grey, o);
      BoardDetection d;
      d.found = r.found;
      d.reason = r.reason;
      d.image_px = r.corners_px;
      return d;
    }
  }
  return {};
}

}  // namespace humanpt::calib
