#pragma once
// Closed-form hand-eye solutions (AX = XB) from absolute poses: OpenCV's calibrateHandEye (Tsai, Park,
// Horaud, Andreff, Daniilidis) and ViSP's vpHandEyeCalibration::calibrate. Each runs guarded: a method that
// throws, returns a non-finite or non-rotation matrix, or reports failure is marked failed with the reason;
// the others still run.
//
// Frames: B robot base, F flange, C camera, O target (board or TOB). bTf: flange in base; cTo: target in
// camera; the result fTc: camera on the flange. Millimetres.
#include <humanpt/geometry.hpp>

#include <string>
#include <vector>

namespace humanpt::handeye {

struct ClosedFormResult {
  std::string method;      ///< "opencv-tsai", "opencv-park", "opencv-horaud", "opencv-andreff", "opencv-daniilidis", "visp"
  bool ok = false;
  std::string failure;     ///< why not ok
  Pose fTc = Pose::Identity();
};

/// Runs every method on the stations (bTf[i], cTo[i] the same station). Needs at least 3 stations.
/// @throws std::invalid_argument when the sizes differ or there are fewer than 3.
std::vector<ClosedFormResult> closed_form_solutions(const std::vector<Pose>& bTf, const std::vector<Pose>& cTo);

/// The stations the closed-form methods use: greedily, in order, a station is kept when its flange rotation
/// differs by at least `min_rotation_deg` from every station kept before it (the methods take every pair of
/// stations as a motion, and a motion with little rotation gives a badly conditioned axis). Returns indices.
std::vector<int> stations_with_rotation(const std::vector<Pose>& bTf, double min_rotation_deg);

}  // namespace humanpt::handeye
