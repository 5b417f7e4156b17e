#pragma once
// The board's corners in the images of a known camera, for the hand-eye calibration.
//
// The detectors (camera_calibration's detect_board) fit straight edges and lines through a corner's
// neighbourhood; through a lens with distortion a board's edges are curved, and that fit moves every corner
// by a few hundredths of a pixel, the same way at every station (a bias, not noise: on rendered boards
// through the 800 x 600 test camera, k1 -0.28, it put the hand-eye's fTc 0.05 mm off along the optical axis,
// 15 times its SD). When the camera is known, the image is first remapped to the camera's ideal pinhole
// (the same fx fy cx cy, no lens), where the edges are straight; the corners found there are mapped back
// through the lens to measured pixels, which the solver's camera model expects.
#include <humanpt/camera_calibration/through_lens.hpp>

namespace humanpt::handeye {

/// The board found on the image remapped to the camera's ideal pinhole, the corners as measured pixels
/// (camera_calibration/through_lens.hpp, shared with calibrate-camera's second detection pass).
using calib::detect_board_through_lens;
/// detect_in_images with every board found through the camera's lens (through_lens.hpp).
using calib::detect_in_images_through_lens;

}  // namespace humanpt::handeye
