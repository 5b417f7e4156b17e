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
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <opencv2/core/mat.hpp>

#include <string>
#include <vector>

namespace humanpt::handeye {

/// Finds the board in a grey (CV_8UC1) image of `camera` (its size must be the camera's, when the camera
/// gives one): on the image
/// remapped to the ideal pinhole, the corners returned as measured (distorted) pixels in the order of
/// BoardSpec::object_points(). A camera without lens distortion: detect_board on the image as it is.
/// @throws std::invalid_argument when the image's size is not the camera's.
calib::BoardDetection detect_board_through_lens(const cv::Mat& grey, const calib::BoardSpec& spec, const calib::CameraModel& camera);

/// detect_in_images (one observation per file, unreadable files and images of another size than the
/// camera's with their `problem`), each board found with detect_board_through_lens.
std::vector<calib::ViewObservation> detect_in_images_through_lens(const std::vector<std::string>& files, const calib::BoardSpec& board,
                                                                   const calib::CameraModel& camera);

}  // namespace humanpt::handeye
