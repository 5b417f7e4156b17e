#include <humanpt/tob_layout.hpp>

#include <humanpt/config.hpp>

#include <stdexcept>

namespace humanpt {

TobLayout TobLayout::from_config(const ConfigNode& section) {
  TobLayout t;
  if (!section.defined()) return t;
  section.check_keys({"sources", "source_diameter", "tip"});
  const ConfigNode sources = section.child("sources");
  if (sources.defined()) {
    sources.check_keys({"A", "B", "C"});
    t.sources_mm[0] = sources.require<Vec3>("A");
    t.sources_mm[1] = sources.require<Vec3>("B");
    t.sources_mm[2] = sources.require<Vec3>("C");
  }
  t.source_diameter_mm = section.get<double>("source_diameter", t.source_diameter_mm);
  if (section.has("tip")) t.tip_mm = section.require<Vec3>("tip");
  try {
    t.validate();
  } catch (const std::invalid_argument& e) {
    section.fail(e.what());
  }
  return t;
}

void TobLayout::validate() const {
  for (const Vec3& s : sources_mm)
    if (std::abs(s.z()) > 1e-9) throw std::invalid_argument("sources must lie in the plane z = 0");
  const double area2 = (sources_mm[1] - sources_mm[0]).cross(sources_mm[2] - sources_mm[0]).norm();
  const auto sides = side_lengths_mm();
  const double longest = std::max({sides[0], sides[1], sides[2]});
  if (longest <= 0 || area2 < 1e-3 * longest * longest)
    throw std::invalid_argument("sources A, B, C are collinear (expected a triangle)");
  if (!(source_diameter_mm > 0)) throw std::invalid_argument("source_diameter must be > 0 mm");
  const double shortest = std::min({sides[0], sides[1], sides[2]});
  if (shortest < 2 * source_diameter_mm)
    throw std::invalid_argument("sources closer than two diameters: their blobs would merge");
}

std::array<double, 3> TobLayout::side_lengths_mm() const {
  const auto& s = sources_mm;
  return {(s[1] - s[2]).norm(), (s[2] - s[0]).norm(), (s[0] - s[1]).norm()};
}

std::array<Vec3, 3> TobLayout::sources_in_g() const {
  const auto frame = tob_frame_from_points(sources_mm[0], sources_mm[1], sources_mm[2]);
  const Pose gTlayout = frame->inverse();
  return {gTlayout * sources_mm[0], gTlayout * sources_mm[1], gTlayout * sources_mm[2]};
}

std::optional<Pose> tob_frame_from_points(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 g = (a + b + c) / 3.0;
  const Vec3 ra = a - g, rb = b - g;
  const Vec3 W = rb.cross(ra);
  const Vec3 U = -ra;
  const Vec3 V = W.cross(U);
  if (W.norm() < 1e-9 * (ra.squaredNorm() + rb.squaredNorm()) || U.norm() < 1e-12) return std::nullopt;
  Pose cTg = Pose::Identity();
  cTg.linear().col(0) = U.normalized();
  cTg.linear().col(1) = V.normalized();
  cTg.linear().col(2) = W.normalized();
  cTg.translation() = g;
  return cTg;
}

}  // namespace humanpt
