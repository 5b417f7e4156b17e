#pragma once
// The paper's corner detector for a grid of separate dark squares on a light substrate (its appendix):
//  1. binarise (Otsu), "C" = square colour;
//  2. seeds: pixels that are the centre of a 9x9 cross (or 5x5 for small squares) of "C" pixels only;
//  3. ordered seed segmentation: the first square grows from the seed nearest a start point, every next seed
//     is looked for, nearest to the point predicted from the previous square's centre and slope, only in a
//     region around that point, and its square grown from it (pixels connected to the seed);
//  4. each square's four corners: the two 11x11 X-shape templates (centre "C" and centre "S"; one leg of the
//     X in the square's colour, three in the substrate's), rotated by 90 deg for each corner, scanned over
//     the square's region; the corner is the centre of the cluster of detecting pixels;
//  5. sub-pixel refinement on the grey image: each square edge's 50% grey crossings between its corners,
//     fitted with a line, then the line refined on the band's pixels themselves by fitting a blurred step
//     (free of the interpolation's phase error, which does not average out along edges near a pixel axis);
//     the corner is the intersection of its two edges' lines.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <string>
#include <vector>

namespace humanpt::calib {

struct SquareGridOptions {
  int cols = 7, rows = 5;       ///< squares per row, rows of squares
  double pitch_over_side = 1.5; ///< centre pitch / square side (board geometry)
  cv::Point2f start_px{-1, -1}; ///< start point of the segmentation; default (negative): image centre
  bool refine = true;           ///< step 5 (off: the template cluster centres)
  bool pixel_edge_fit = true;   ///< step 5's line refined on the pixels (off: the profiles' lines; for comparisons)
};

struct SquareGridResult {
  bool found = false;
  std::string reason;
  /// cols * rows * 4 corners: squares row-major, each square's corners in board order (see BoardSpec).
  std::vector<cv::Point2f> corners_px;
  int squares_found = 0;
  int template_corners = 0;  ///< corners found by the X templates (the rest: from the square's outline)
};

/// @param grey CV_8UC1. Never throws on image content: a board that is not found gives found = false.
SquareGridResult detect_square_grid(const cv::Mat& grey, const SquareGridOptions& options);

}  // namespace humanpt::calib
