#pragma once
// Board detection through a known lens, and the calibration that uses it for a second detection pass.
//
// The detectors (detect_board) fit straight edges and lines through a corner's neighbourhood; through a lens
// with distortion a board's edges are curved, and that fit moves every corner by a few hundredths of a pixel,
// outward from the image's centre (a bias, not noise: 0.013-0.015 px on average on rendered square grids
// through the 800 x 600 test camera, k1 -0.28). When the lens is known, the image is first remapped to the
// camera's ideal pinhole (the same fx fy, no lens, on a canvas that holds the whole field of view), where the
// edges are straight; the corners found there are mapped back through the lens to measured pixels, which
// the calibration's camera model expects. The calibration itself gives a lens good enough for that: detect,
// calibrate, detect again through the result's lens, calibrate again (docs/calibration.md, "Measured").
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/camera_model.hpp>
#include <humanpt/camera_calibration/stereo.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <opencv2/core/mat.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace humanpt::calib {

/// Finds the board in a grey (CV_8UC1) image of `camera` (its size must be the camera's, when the camera
/// gives one) on the image remapped to the ideal pinhole (Lanczos), the corners returned as measured
/// (distorted) pixels in the order of BoardSpec::object_points(). A camera without lens distortion:
/// detect_board on the image as it is.
/// @throws std::invalid_argument when the image's size is not the camera's.
BoardDetection detect_board_through_lens(const cv::Mat& grey, const BoardSpec& spec, const CameraModel& camera);

/// detect_in_images (one observation per file, unreadable files and images of another size than the
/// camera's with their `problem`), each board found with detect_board_through_lens.
std::vector<ViewObservation> detect_in_images_through_lens(const std::vector<std::string>& files, const BoardSpec& board,
                                                           const CameraModel& camera);

/// The grey image of view `index` (empty when it cannot be had: the view keeps its first detection).
using ViewImage = std::function<cv::Mat(std::size_t index)>;

/// How many passes through the lens, and when to stop early.
struct LensPassOptions {
  int max_passes = 2;          ///< detection passes through the lens after the first calibration (0: none)
  double converged_px = 0.01;  ///< stop when a pass moves the model by less than this over the image, px
};

/// What the passes did, for the report.
struct LensPassSummary {
  int passes = 0;                  ///< passes through the lens done
  std::vector<double> change_px;   ///< per pass: largest projection difference to the model before, px
  int kept_first = 0;              ///< views (last pass) whose board was not found through the lens: first corners kept
  int found_again = 0;             ///< views without a board on the image as it is, found through the lens (last pass)
  CalibrationResult first;         ///< the calibration from the first detection (the images as they are)
};

/// The views' boards found again through `camera`'s lens (detect_board_through_lens on `image(i)`). A view
/// whose board is not found there keeps its points (counted in `kept_first`); a view without points before
/// gains them when the board is found now (`found_again`). Views without an image are kept as they are.
std::vector<ViewObservation> redetect_through_lens(const std::vector<ViewObservation>& views, const ViewImage& image,
                                                   const BoardSpec& spec, const CameraModel& camera,
                                                   int* kept_first = nullptr, int* found_again = nullptr);

/// calibrate_camera on `views` (the boards found on the images as they are), then up to max_passes times:
/// every view re-detected through the last result's lens (redetect_through_lens) and calibrated again.
/// `views` becomes the observations of the last pass (for cross_validate and the report).
/// @throws what calibrate_camera throws (the first calibration's TooFewViews too).
CalibrationResult calibrate_camera_through_lens(std::vector<ViewObservation>& views, const ViewImage& image,
                                                const BoardSpec& spec, cv::Size image_size,
                                                const CalibrationOptions& options = {}, const LensPassOptions& passes = {},
                                                LensPassSummary* summary = nullptr);

/// The same for the PSVS's pair: calibrate_stereo, then every right view re-detected through the right
/// virtual camera's lens and every left view through the left's, and calibrate_stereo again. `right` and
/// `left` become the last pass's observations. `summary` (if given) describes the right camera's passes and
/// `change_px` the larger of the two cameras' changes.
/// @throws what calibrate_stereo throws.
StereoResult calibrate_stereo_through_lens(std::vector<ViewObservation>& right, std::vector<ViewObservation>& left,
                                           const ViewImage& right_image, const ViewImage& left_image,
                                           const BoardSpec& spec, cv::Size image_size,
                                           const CalibrationOptions& options = {}, const LensPassOptions& passes = {},
                                           LensPassSummary* summary = nullptr);

/// A ViewImage that reads each view's file (its `name`) as grey; empty when unreadable.
ViewImage image_files(const std::vector<ViewObservation>& views);

}  // namespace humanpt::calib
