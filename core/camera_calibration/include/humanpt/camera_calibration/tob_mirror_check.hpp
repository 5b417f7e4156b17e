#pragma once
// The live mirror alignment check from the TOB (no board, no covered light path): the rotation of the left
// virtual camera measured from one complex image of the TOB's three sources. Three pairs give three row
// residuals (the rotation about x and z) and, through the known layout, three side lengths (about y: it
// changes every disparity, so the triangulated triangle's size). check-mirrors --config prints it every frame
// so that a technician can turn a mirror screw and watch it fall.
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/tob_layout.hpp>

#include <array>
#include <string>
#include <vector>

namespace humanpt::calib {

struct TobMirrorEstimate {
  bool found = false;
  std::string reason;               ///< why not, when !found
  Vec3 left_rotation_deg{0, 0, 0};  ///< the left camera's axes in C (psvs.left_rotation_deg's convention), deg
  double rms_row_px = 0;            ///< rows of the three pairs after the fit (noise only when the fit is right)
  double rms_side_mm = 0;           ///< the layout's sides after the fit
  double distance_mm = 0;           ///< mean depth of the sources
  std::array<int, 3> right_blob{{-1, -1, -1}}, left_blob{{-1, -1, -1}};  ///< indices into the blobs given
};

/// One frame. `blobs_px`: undistorted blob centres of the complex image. `model` gives the intrinsics and the
/// optical centres (any left_rotation_deg in it is ignored: the whole rotation is measured). `start_deg`:
/// the last frame's answer, or zero. Every split of the blobs into three right and three left views (the
/// eight brightest blobs at most, given in order of brightness) is fitted; the lowest cost wins, and it must
/// explain the rows within `row_tolerance_px` and the sides within `side_tolerance_mm`.
TobMirrorEstimate estimate_mirror_rotation(const PsvsModel& model, const TobLayout& layout,
                                           const std::vector<Vec2>& blobs_px, const Vec3& start_deg = Vec3::Zero(),
                                           double row_tolerance_px = 1.0, double side_tolerance_mm = 1.0);

}  // namespace humanpt::calib
