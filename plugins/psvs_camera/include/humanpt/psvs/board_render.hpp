#pragma once
// Rendered calibration boards with their ground truth: a planar board (chessboard, symmetric circle grid, the
// paper's grid of separate squares) seen by a pinhole camera with OpenCV's lens distortion (k1 k2 p1 p2 k3),
// area-sampled, then blurred and noised. For the camera calibration's tests and benchmarks.
//
// Frames: the camera frame C (x right, y down, z along the optical axis); the board frame B with its origin at
// the first feature point, x along a row, y down the columns, the printed face looking along -z. cTb maps B
// to C, mm. Pixel centres are at integer coordinates.
#include <humanpt/geometry.hpp>
#include <humanpt/psvs/psvs_model.hpp>

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

namespace humanpt {

/// The printed pattern. Feature points, in B: chessboard inner corners (i * square, j * square), circle
/// centres (i * square, j * square), square corners (i * pitch + {0, s}, j * pitch + {0, s}) in the order
/// TL TR BR BL per square, squares row-major (the order of humanpt::calib::BoardSpec::object_points()).
struct BoardPattern {
  enum class Kind { chessboard, circles, squares };
  Kind kind = Kind::chessboard;
  int cols = 9, rows = 6;     ///< inner corners (chessboard), discs, or squares per row / column
  double square_mm = 25;      ///< square side (chessboard, squares) or disc spacing (circles)
  double pitch_mm = 0;        ///< squares: centre pitch
  double disc_diameter_mm = 0;  ///< circles: 0 = half the spacing
  bool light_discs = false;   ///< circles: light discs on a dark board
  double margin_mm = 0;       ///< substrate around the pattern; 0 = one square / spacing

  std::vector<Vec3> feature_points_mm() const;
  /// Fraction of "dark" print at board point (x, y) mm: 0 or 1 (the raster samples it).
  bool dark_at(double x_mm, double y_mm) const;
  /// The board's outline in B: [x_min, x_max] x [y_min, y_max].
  std::array<double, 4> extent_mm() const;
};

/// A pinhole camera with OpenCV's distortion. For a PSVS virtual camera the centre of projection is offset
/// from C's origin and the distortion acts about the real camera's centre: see psvs_view().
struct BoardCamera {
  int width = 640, height = 480;
  double fx = 800, fy = 800, cx = 319.5, cy = 239.5;
  std::vector<double> distortion;  ///< k1 k2 p1 p2 [k3], empty = none
  // Distortion normalisation (defaults: fx fy cx cy). Distorted = centre + f * D((ideal - centre) / f).
  double dist_fx = 0, dist_fy = 0, dist_cx = -1, dist_cy = -1;
  Vec3 centre_mm{0, 0, 0};         ///< optical centre in C
  Mat3 axes = Mat3::Identity();    ///< the camera's axes in C (columns); not identity: a misaligned mirror

  /// Ideal (undistorted) image point of a point of C. Requires z > centre.z.
  Vec2 project_ideal(const Vec3& p_c) const;
  /// The lens: ideal px -> measured px.
  Vec2 distort(const Vec2& ideal_px) const;
  /// Inverse of distort (Newton iterations to 1e-12 px), for the raster.
  Vec2 undistort(const Vec2& measured_px) const;
  /// One virtual camera of a PSVS (right = virtual camera 1), with the model's intrinsics, optical centre and
  /// lens (which acts about the real camera's centre).
  static BoardCamera psvs_view(const PsvsModel& model, bool left);
};

struct BoardRenderOptions {
  double dark_grey = 30, light_grey = 220;
  double background_grey = 110;  ///< beyond the board
  double blur_sigma_px = 0;
  double noise_sigma = 0;
  int samples = 6;               ///< area samples per pixel edge
  std::uint64_t seed = 1;
};

struct BoardView {
  cv::Mat image;                     ///< CV_8UC1
  std::vector<Vec2> feature_px;      ///< measured (distorted) image of each feature point
  std::vector<bool> feature_inside;  ///< inside the image by at least 3 px
  bool all_inside = false;
};

/// The board pose cTb that puts the board's centre at `centre_c` (mm, C), tilted by `tilt_deg` about an
/// in-plane axis at `axis_deg` from x, then rolled by `roll_deg` about the optical axis.
Pose board_pose(const BoardPattern& pattern, const Vec3& centre_c, double tilt_deg, double axis_deg, double roll_deg);

/// Renders the board at pose cTb. @throws std::invalid_argument when the board is not wholly in front of the
/// camera or the camera's parameters are not finite and positive.
BoardView render_board(const BoardPattern& pattern, const BoardCamera& camera, const Pose& cTb,
                       const BoardRenderOptions& options);

}  // namespace humanpt
