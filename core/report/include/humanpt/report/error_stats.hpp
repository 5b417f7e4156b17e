#pragma once
// Error statistics of recorded state vectors against ground truth, and deviation of a recorded path
// from its ideal geometry (circle, polyline). Lengths in mm, angles in degrees.
#include <humanpt/geometry.hpp>
#include <humanpt/report/recorder.hpp>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace humanpt::report {

/// One value per axis, in the order x y z (mm), yaw pitch roll (deg).
using AxisValues = std::array<double, 6>;
/// Axis names used in tables and JSON keys.
inline constexpr std::array<const char*, 6> kAxisNames = {"x", "y", "z", "yaw", "pitch", "roll"};

/// Per-axis statistics of e = measured - truth (angle errors wrapped to [-180, 180)).
struct ErrorTable {
  AxisValues me{};     ///< mean error
  AxisValues mae{};    ///< mean absolute error
  AxisValues max_e{};  ///< maximum absolute error
  AxisValues sd{};     ///< sample standard deviation of e (divisor n - 1; 0 for one sample)
  std::size_t samples = 0;
  std::string state = "X_WG";  ///< which state was scored: "X_WG" or the tip "X_WP"
};

/// Wraps an angle to [-180, 180) degrees.
double wrap_angle_deg(double deg);

/// Errors of paired samples. @throws std::invalid_argument if the sizes differ or are zero.
ErrorTable compute_errors(const std::vector<StateVector>& measured, const std::vector<StateVector>& truth);
/// Errors over the rows that have both the measured and the true state (of G, or of the tip P when
/// `tip`). @throws std::invalid_argument if no row has both.
ErrorTable compute_errors(const std::vector<RecordRow>& rows, bool tip = false);

/// Distance from p to the circle with the given centre, plane normal (any length > 0) and radius.
/// @throws std::invalid_argument for a zero normal or a negative radius.
double distance_to_circle(const Vec3& p, const Vec3& centre, const Vec3& normal, double radius_mm);
/// Distance from p to the polyline through `vertices` (closed: last joins first; one vertex: a point).
/// @throws std::invalid_argument if `vertices` is empty.
double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& vertices, bool closed);

/// Summary of point-to-path distances, mm.
struct DistanceSummary {
  double mean_mm = 0;
  double max_mm = 0;
  double rms_mm = 0;
  std::size_t count = 0;
};
/// @throws std::invalid_argument if `distances_mm` is empty.
DistanceSummary summarize_distances(const std::vector<double>& distances_mm);

}  // namespace humanpt::report
