#pragma once
// psvs_render's PNG output: encoded in memory, then written whole or not at all (humanpt/atomic_file.hpp).
#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>

#include <opencv2/core/mat.hpp>
#include <opencv2/imgcodecs.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace humanpt::render_tool {

/// @throws InputError "<path>: PNG encoding failed" or write_file_atomic's "<path>: cannot write: <reason>".
inline void write_png(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) throw InputError(path + ": PNG encoding failed");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace humanpt::render_tool
