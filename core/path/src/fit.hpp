#pragma once
// Least-squares primitives shared by the clean-up and the segmentation (internal).
#include <humanpt/geometry.hpp>

#include <vector>

namespace humanpt::path::detail {

struct Line3 {
  Vec3 point = Vec3::Zero(), dir = Vec3::UnitX();
  double distance(const Vec3& p) const { return (p - point - dir * dir.dot(p - point)).norm(); }
  Vec3 project(const Vec3& p) const { return point + dir * dir.dot(p - point); }
};

struct Circle3 {
  Vec3 centre = Vec3::Zero(), normal = Vec3::UnitZ();
  double radius = 0;
  bool ok = false;
  double distance(const Vec3& p) const;
};

/// Total-least-squares line through points [first, last] of p.
Line3 fit_line(const std::vector<Vec3>& p, int first, int last);
/// Plane (PCA) + circle (algebraic fit refined by Gauss-Newton on the geometric distance).
Circle3 fit_circle(const std::vector<Vec3>& p, int first, int last);

}  // namespace humanpt::path::detail
