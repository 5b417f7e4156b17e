#pragma once
// The calibration report's PNG plots, drawn with OpenCV, each written complete or not at all by
// report::write_png_atomic; @throws its InputError (a std::runtime_error) naming the file when it cannot be.
#include <humanpt/camera_calibration/zhang.hpp>

#include <string>

namespace humanpt::calib {

/// Bars of every view's RMS (px): used views blue, rejected red, the overall RMS as a line.
void plot_view_rms(const std::string& path, const CalibrationResult& r);
/// Every used point's residual as an arrow over the image, magnified (the factor is written on the plot).
void plot_residuals(const std::string& path, const CalibrationResult& r);
/// The lens's distortion field: arrows from where the pinhole puts a ray to where the lens puts it, and the
/// displacement's magnitude as contours (px).
void plot_distortion(const std::string& path, const CameraModel& c);
/// The projection uncertainty over the image (projection_uncertainty of the result's covariance, px) as
/// shading and contours, the used points as dots (where the views put the board) and the largest value marked.
void plot_projection_uncertainty(const std::string& path, const CalibrationResult& r);

}  // namespace humanpt::calib
