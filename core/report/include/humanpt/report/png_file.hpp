#pragma once
// A PNG file that is complete or absent: encoded in memory, then written by write_file_atomic
// (humanpt/atomic_file.hpp). The one PNG writer of the plots, the tools' images and the stations' frames.
#include <opencv2/core/mat.hpp>

#include <string>

namespace humanpt::report {

/// @throws InputError "<path>: cannot encode the image as PNG (<reason>)" (an empty image; one that is not
/// 1, 3 or 4 channels of 8 or 16 bits, which OpenCV would convert without a word) or write_file_atomic's
/// "<path>: cannot write: <OS reason>"; no file is left either way.
void write_png_atomic(const std::string& path, const cv::Mat& image);

}  // namespace humanpt::report
