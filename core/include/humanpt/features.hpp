#pragma once
// What the detector finds in one complex image, and what the pose estimator makes of it.
#include <humanpt/geometry.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanpt {

/// One light blob in the complex image. Pixel (column i, row j) has its centre at (u, v) = (i, j).
struct Blob {
  Vec2 centre_px{0, 0};   ///< sub-pixel, background-subtracted grey-weighted centre
  double area_px = 0;     ///< pixels above threshold
  double mass = 0;        ///< sum of (grey - background) over the blob's support
  int bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;
};

/// Source labels, A = apex of the layout. Unknown when a partial view leaves it ambiguous.
enum class SourceLabel { A = 0, B = 1, C = 2, Unknown = 3 };
const char* to_string(SourceLabel label);

/// The two views of one light source and its triangulated position in the camera frame C.
struct SourcePair {
  SourceLabel label = SourceLabel::Unknown;
  int right_blob = -1, left_blob = -1;  ///< indices into Detection::blobs
  Vec2 right_px{0, 0}, left_px{0, 0};   ///< undistorted image points
  Vec3 point_mm{0, 0, 0};               ///< ^C p, mm
};

/// Outcome of one detection.
struct Detection {
  std::vector<Blob> blobs;        ///< accepted blobs (specks, hot pixels and streaks removed)
  std::vector<SourcePair> pairs;  ///< paired and labelled sources, at most three
  bool complete() const { return pairs.size() == 3; }
  bool partial() const { return !pairs.empty() && pairs.size() < 3; }
  bool used_tracking = false;     ///< true when the tracking windows sufficed (no full-frame search)
  std::string error;              ///< why fewer than three sources were found; empty when complete
  /// Every blob centre and every triangulated point is finite (checked before the loop uses them).
  bool all_finite() const {
    for (const auto& b : blobs)
      if (!b.centre_px.allFinite()) return false;
    for (const auto& p : pairs)
      if (!p.point_mm.allFinite() || !p.right_px.allFinite() || !p.left_px.allFinite()) return false;
    return true;
  }
};

/// The TOB pose in the camera frame.
struct PoseResult {
  bool ok = false;
  Pose cTg = Pose::Identity();   ///< ^C T_G
  std::vector<SourcePair> pairs; ///< points refined by the estimator (same order as the detection)
  double rms_reprojection_px = 0;
  std::string error;
};

}  // namespace humanpt
