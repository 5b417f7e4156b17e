#pragma once
// The target object (TOB): three planar light sources A, B, C on a triangle, A the apex.
#include <humanpt/geometry.hpp>

#include <array>
#include <optional>

namespace humanpt {

class ConfigNode;

/// Source layout in the TOB's own drawing frame (mm, z = 0), as in the config's `tob` section.
struct TobLayout {
  std::array<Vec3, 3> sources_mm{Vec3(10, 0, 0), Vec3(0, 30, 0), Vec3(20, 30, 0)};  ///< A, B, C
  double source_diameter_mm = 3.5;
  std::optional<Vec3> tip_mm;  ///< ^G t_P of the driver tip (key `tip`), when one is configured

  /// Reads and validates the `tob` section. @throws ConfigError on a bad key or a degenerate triangle.
  static TobLayout from_config(const ConfigNode& section);
  /// @throws std::invalid_argument when the triangle is degenerate or the diameter is not positive.
  void validate() const;

  /// Side lengths |BC|, |CA|, |AB| in mm (index i is the side opposite source i).
  std::array<double, 3> side_lengths_mm() const;
  /// The sources in the TOB frame G of eq. 7-8 (origin at the centroid, u = -Ra direction, w = Rb x Ra).
  std::array<Vec3, 3> sources_in_g() const;
};

/// TOB frame ^C T_G from the three source centres by eq. 7-8; nullopt when the points are collinear.
std::optional<Pose> tob_frame_from_points(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace humanpt
