#pragma once
// Path clean-up of a recorded tip (or G) path: outlier rejection, corner-keeping smoothing, arc-length
// resampling, quaternion smoothing, and segmentation into lines and circular arcs (docs/path.md).
// Frames in W, lengths in mm, angles in degrees at the boundary (PSVS_MODEL.md).
#include <humanpt/geometry.hpp>
#include <humanpt/numbers.hpp>

#include <string>
#include <vector>

namespace humanpt::path {

using Quat = Eigen::Quaterniond;

/// A recorded path: positions and orientations in W, in recording order.
struct RawPath {
  std::vector<Vec3> p_mm;
  std::vector<Quat> q;  ///< same length as p_mm
};

struct CleanOptions {
  double outlier_mm = 1.0;          ///< a point further than this from both one-sided local fits is an outlier
  int outlier_half_window = 3;      ///< points on each side used by the local fits
  double corner_angle_deg = 30.0;   ///< turning angle over +-corner_window_mm that makes a corner
  double corner_window_mm = 8.0;    ///< arc-length arm of the turning-angle measure
  double smooth_half_width_mm = 6.0;    ///< moving average along arc length, inside each corner-free piece
  double spacing_mm = 2.0;              ///< resampling step (each piece gets len/ceil(len/spacing))
  double orientation_half_width_mm = 10.0;  ///< window of the quaternion average
  double tolerance_mm = 0.5;        ///< max fit error of a line or arc segment
};

/// The allowed range of each option, declared once: clean_path checks them and the CLI validates its
/// options against the same ranges (a negative or NaN smoothing width made the program hold -nan).
struct CleanLimits {
  static NumberRange outlier_mm() { return NumberRange::positive(1e4); }
  static NumberRange corner_angle_deg() { return {0, 180, true}; }
  static NumberRange corner_window_mm() { return NumberRange::positive(1e4); }
  static NumberRange smooth_half_width_mm() { return NumberRange::non_negative(1e4); }
  static NumberRange spacing_mm() { return NumberRange::positive(1e4); }
  static NumberRange orientation_half_width_mm() { return NumberRange::non_negative(1e4); }
  static NumberRange tolerance_mm() { return NumberRange::positive(1e3); }
};

/// @throws std::invalid_argument "clean_path: <field>: expected <range>, got <value>" for the first
/// option outside its CleanLimits range (outlier_half_window: 1 to 1000).
void check_options(const CleanOptions& options);

enum class SegmentKind { kLine, kArc };
const char* to_string(SegmentKind kind);

/// One primitive of the cleaned path, covering samples [first, last] (shared end points).
struct Segment {
  SegmentKind kind = SegmentKind::kLine;
  int first = 0, last = 0;
  double s_start_mm = 0, s_end_mm = 0;
  double max_error_mm = 0;  ///< largest distance of a covered sample from the fitted primitive
  Vec3 start_mm = Vec3::Zero(), end_mm = Vec3::Zero();  ///< line: projections of the end samples
  // Arc: points c + r (cos a u + sin a v), v = normal x u, a from start to end angle (increasing).
  Vec3 centre_mm = Vec3::Zero(), normal = Vec3::UnitZ(), u_axis = Vec3::UnitX();
  double radius_mm = 0, start_angle_deg = 0, end_angle_deg = 0;
};

/// One sample of the cleaned path.
struct PathSample {
  double s_mm = 0;  ///< arc length from the first sample
  Vec3 p_mm = Vec3::Zero();
  Quat q = Quat::Identity();
  int segment = 0;  ///< index into the segment list (a breakpoint belongs to the following segment)
};

struct CleanResult {
  std::vector<PathSample> path;
  std::vector<Segment> segments;
  std::vector<int> outliers;     ///< indices into the raw path
  std::vector<Vec3> corners_mm;  ///< refined corner vertices (intersections of the side lines)
};

/// Indices of outliers: points whose distance from the line fitted to the `half_window` previous
/// points, and from the line fitted to the next ones, both exceed `threshold_mm`.
/// Two passes: the second re-tests flagged points with the flagged ones left out of the fits.
std::vector<int> find_outliers(const std::vector<Vec3>& p_mm, double threshold_mm, int half_window);

/// Indices of corners: local maxima of the turning angle over +-window_mm above angle_deg.
std::vector<int> find_corners(const std::vector<Vec3>& p_mm, double angle_deg, double window_mm);

/// Weighted mean of unit quaternions in the tangent space of the first (iterated to the Karcher mean).
Quat mean_quaternion(const std::vector<Quat>& q, const std::vector<double>& weights);

/// Orientation at each of `s_out_mm`: Gaussian-weighted (sigma = half_width / 2) tangent-space mean of
/// the samples q at s_mm within +-half_width_mm (the nearest sample when none is in the window).
std::vector<Quat> smooth_orientations(const std::vector<double>& s_mm, const std::vector<Quat>& q,
                                      const std::vector<double>& s_out_mm, double half_width_mm);

/// Split-and-merge segmentation of sample positions into lines and arcs within tolerance_mm; the
/// samples in `breaks` (sorted) always start a new segment before the merge pass. Sets sample.segment.
std::vector<Segment> segment_path(std::vector<PathSample>& path, double tolerance_mm,
                                  const std::vector<int>& breaks = {});

/// The whole clean-up. @throws std::invalid_argument for fewer than 5 points, a non-finite value,
/// mismatched sizes or an option outside its range (check_options).
CleanResult clean_path(const RawPath& raw, const CleanOptions& options = {});

}  // namespace humanpt::path
