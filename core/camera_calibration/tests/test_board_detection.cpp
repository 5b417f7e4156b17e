// Board detection on rendered boards against the renderer's truth.
#include "board_scenes.hpp"

#include <humanpt/camera_calibration/square_grid.hpp>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <algorithm>

namespace humanpt::calib {
namespace {

using namespace testing;

BoardRenderOptions nuisances(double blur, double noise, unsigned seed) {
  BoardRenderOptions o;
  o.blur_sigma_px = blur, o.noise_sigma = noise, o.seed = seed;
  return o;
}

TEST(BoardSpec, ObjectPointsMatchTheRenderersFeaturePoints) {
  for (BoardKind k : {BoardKind::chessboard, BoardKind::circles, BoardKind::squares}) {
    BoardSpec s;
    s.kind = k, s.cols = 4, s.rows = 3, s.square_mm = 20, s.pitch_mm = 32;
    const auto obj = s.object_points();
    const auto truth = pattern_of(s).feature_points_mm();
    ASSERT_EQ(obj.size(), truth.size());
    ASSERT_EQ(int(obj.size()), s.point_count());
    for (size_t i = 0; i < obj.size(); ++i) {
      EXPECT_NEAR(obj[i].x, truth[i].x(), 1e-4);
      EXPECT_NEAR(obj[i].y, truth[i].y(), 1e-4);
    }
  }
}

TEST(BoardSpec, RejectsBadGeometryNamingTheOption) {
  BoardSpec s;
  s.kind = BoardKind::squares, s.cols = 7, s.rows = 5, s.square_mm = 20, s.pitch_mm = 15;
  try {
    s.validate();
    FAIL() << "pitch below the square side accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--pitch-mm"), std::string::npos);
  }
  EXPECT_THROW(parse_board_kind("checker"), std::invalid_argument);
}

// The paper's detector: every corner of every square, ordered, at tilts to 60 deg with distortion, blur and
// noise sigma 2; the median corner error at most 0.05 px.
TEST(SquareGrid, FindsAndOrdersEveryCornerToSixtyDegrees) {
  BoardSpec s;
  s.kind = BoardKind::squares, s.cols = 7, s.rows = 5, s.square_mm = 20, s.pitch_mm = 30;
  const BoardCamera cam = test_camera();
  const BoardPattern pat = pattern_of(s);
  std::vector<double> all;
  int views = 0;
  for (double tilt : {0.0, 20.0, 40.0, 60.0}) {
    for (double axis : {0.0, 60.0, 135.0}) {
      const Pose cTb = board_pose(pat, Vec3(15, -10, 600), tilt, axis, 12);
      const BoardView v = render_board(pat, cam, cTb, nuisances(1.0, 2.0, unsigned(tilt + axis)));
      ASSERT_TRUE(v.all_inside);
      const BoardDetection d = detect_board(v.image, s);
      ASSERT_TRUE(d.found) << "tilt " << tilt << " axis " << axis << ": " << d.reason;
      ASSERT_EQ(int(d.image_px.size()), s.point_count());
      const auto e = corner_errors(s, d.image_px, v.feature_px);
      EXPECT_LT(*std::max_element(e.begin(), e.end()), 0.5) << "tilt " << tilt << " axis " << axis;
      for (size_t k = 0; k < e.size(); ++k)
        if (e[k] > 0.5) std::printf("  tilt %g axis %g: corner %zu at (%.1f, %.1f) off by %.2f px\n", tilt, axis, k,
                                    d.image_px[k].x, d.image_px[k].y, e[k]);
      all.insert(all.end(), e.begin(), e.end());
      ++views;
    }
  }
  const double med = median(all);
  std::printf("square grid: %d views, %zu corners, median error %.4f px\n", views, all.size(), med);
  EXPECT_LE(med, 0.05);
}

// Step 5's line fit on the pixels (square_grid.hpp): on a board square to the image, every edge within a
// degree of a pixel axis, where the profiles' lines were furthest off (docs/calibration.md section 1), the
// corners are closer to the truth with it than without, at each of five sub-pixel placements of the board.
TEST(SquareGrid, EdgesAlongThePixelAxesAreFittedOnThePixels) {
  BoardSpec s;
  s.kind = BoardKind::squares, s.cols = 7, s.rows = 5, s.square_mm = 20, s.pitch_mm = 30;
  BoardCamera cam = test_camera();
  cam.distortion.clear();  // straight edges: the lines are the model, the phase error the only difference
  const BoardPattern pat = pattern_of(s);
  SquareGridOptions with, without;
  with.cols = without.cols = 7, with.rows = without.rows = 5, with.pitch_over_side = without.pitch_over_side = 1.5;
  without.pixel_edge_fit = false;
  double sum_with = 0, sum_without = 0;
  for (int k = 0; k < 5; ++k) {
    const Pose cTb = board_pose(pat, Vec3(0.13 * k, 0.11 * k, 600), 0, 0, 0.5);
    const BoardView v = render_board(pat, cam, cTb, nuisances(0.8, 2.0, unsigned(7 + k)));
    const SquareGridResult a = detect_square_grid(v.image, with), b = detect_square_grid(v.image, without);
    ASSERT_TRUE(a.found && b.found) << k << ": " << a.reason << " / " << b.reason;
    auto rms = [&](const std::vector<cv::Point2f>& found) {
      double e2 = 0;
      const auto e = corner_errors(s, found, v.feature_px);
      for (double x : e) e2 += x * x / double(e.size());
      return std::sqrt(e2);
    };
    const double ra = rms(a.corners_px), rb = rms(b.corners_px);
    std::printf("  placement %d: RMS corner error %.4f px with the pixel fit, %.4f px with the profiles' lines\n", k, ra, rb);
    EXPECT_LT(ra, rb) << k;
    sum_with += ra, sum_without += rb;
  }
  EXPECT_LT(sum_with, 0.8 * sum_without);
}

TEST(SquareGrid, ReportsAWrongSquareCount) {
  BoardSpec s;
  s.kind = BoardKind::squares, s.cols = 7, s.rows = 5, s.square_mm = 20, s.pitch_mm = 30;
  const BoardPattern pat = pattern_of(s);
  const BoardView v = render_board(pat, test_camera(), board_pose(pat, Vec3(0, 0, 600), 10, 0, 0), nuisances(0.8, 1, 1));
  BoardSpec wrong = s;
  wrong.cols = 6;
  const BoardDetection d = detect_board(v.image, wrong);
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.reason.find("expected 6 x 5"), std::string::npos) << d.reason;
  const BoardDetection blank = detect_board(cv::Mat(600, 800, CV_8UC1, cv::Scalar(200)), s);
  EXPECT_FALSE(blank.found);
  EXPECT_FALSE(blank.reason.empty());
}

// Chessboards: found by findChessboardCornersSB, refined by cornerSubPix in a window fitted to each corner's
// squares. Against the renderer's truth at tilts to 60 deg (distortion, blur 1, noise 2): median corner error at
// most 0.05 px, and closer than findChessboardCornersSB's own sub-pixel corners (CALIB_CB_ACCURACY), the
// detector before, on the same images.
TEST(Chessboard, CornersWithinFiveHundredthsOfAPixelToSixtyDegrees) {
  BoardSpec s;
  s.kind = BoardKind::chessboard, s.cols = 9, s.rows = 6, s.square_mm = 25;
  const BoardPattern pat = pattern_of(s);
  std::vector<double> ours, sb;
  for (double tilt : {0.0, 30.0, 45.0, 60.0}) {
    for (double axis : {0.0, 60.0, 135.0}) {
      const BoardView v = render_board(pat, test_camera(), board_pose(pat, Vec3(20, -10, 560), tilt, axis, 5),
                                       nuisances(1.0, 2.0, unsigned(3 + tilt + axis)));
      const BoardDetection d = detect_board(v.image, s);
      ASSERT_TRUE(d.found) << "tilt " << tilt << " axis " << axis << ": " << d.reason;
      const auto e = corner_errors(s, d.image_px, v.feature_px);
      ours.insert(ours.end(), e.begin(), e.end());
      std::vector<cv::Point2f> p;
      ASSERT_TRUE(cv::findChessboardCornersSB(v.image, {s.cols, s.rows}, p, cv::CALIB_CB_NORMALIZE_IMAGE |
                                                                              cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY));
      const auto f = corner_errors(s, p, v.feature_px);
      sb.insert(sb.end(), f.begin(), f.end());
    }
  }
  std::printf("chessboard, 12 views at tilts 0-60 deg: median corner error %.4f px (SB with CALIB_CB_ACCURACY %.4f px)\n",
              median(ours), median(sb));
  EXPECT_LE(median(ours), 0.05);
  EXPECT_LT(median(ours), median(sb));
}

// The refinement window: 0.35 x the perpendicular distance to the next grid lines, 2 to 11 px (a sheared grid:
// the rows 20 px apart perpendicularly, the columns 30 px apart along the rows, slanted by 45 deg).
TEST(Chessboard, RefinementWindowFitsTheSquares) {
  std::vector<cv::Point2f> grid;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 4; ++i) grid.emplace_back(float(100 + 30 * i + 20 * j), float(100 + 20 * j));
  // Column lines run along (20, 20)/sqrt(2): a neighbour in the row is 30 / sqrt(2) = 21.2 px from it.
  EXPECT_EQ(chessboard_window_half_px(grid, 4, 3, 5), int(0.35 * 20));
  EXPECT_EQ(chessboard_window_half_px(grid, 4, 3, 5, 0.5), int(0.5 * 20));
  std::vector<cv::Point2f> wide;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) wide.emplace_back(float(200 * i), float(200 * j));
  EXPECT_EQ(chessboard_window_half_px(wide, 2, 2, 0), 11);
  std::vector<cv::Point2f> tiny;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) tiny.emplace_back(float(4 * i), float(4 * j));
  EXPECT_EQ(chessboard_window_half_px(tiny, 2, 2, 3), 2);
}

TEST(CircleGrid, DarkAndLightDiscs) {
  BoardSpec s;
  s.kind = BoardKind::circles, s.cols = 6, s.rows = 6, s.square_mm = 34;
  for (bool light : {false, true}) {
    BoardPattern pat = pattern_of(s);
    pat.light_discs = light;
    const BoardView v = render_board(pat, test_camera(), board_pose(pat, Vec3(0, 0, 700), 25, 100, 0), nuisances(1.0, 2.0, 4));
    const BoardDetection d = detect_board(v.image, s);
    ASSERT_TRUE(d.found) << (light ? "light: " : "dark: ") << d.reason;
    // Blob centroids are the ellipse centres, not the projected disc centres: a known perspective bias.
    EXPECT_LT(median(corner_errors(s, d.image_px, v.feature_px)), 0.3);
  }
}

}  // namespace
}  // namespace humanpt::calib
