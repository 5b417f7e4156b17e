#include <humanpt/atomic_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/report/png_file.hpp>

#include <opencv2/imgcodecs.hpp>

#include <string_view>
#include <vector>

namespace humanpt::report {

void write_png_atomic(const std::string& path, const cv::Mat& image) {
  // OpenCV's encoder converts other depths to 8 bits without a word (0.5 becomes 0 or 1): refuse them.
  const int depth = image.depth(), channels = image.channels();
  if (!image.empty() && (!(depth == CV_8U || depth == CV_16U) || !(channels == 1 || channels == 3 || channels == 4)))
    throw InputError(path + ": cannot encode the image as PNG (" + std::to_string(channels) + " channel(s) of depth " +
                     std::to_string(depth) + "; PNG holds 1, 3 or 4 channels of 8 or 16 bits)");
  std::vector<uchar> png;
  bool encoded = false;
  try {
    encoded = !image.empty() && cv::imencode(".png", image, png);
  } catch (const cv::Exception& e) {  // a type PNG cannot hold: OpenCV says which
    throw InputError(path + ": cannot encode the image as PNG (" + e.what() + ")");
  }
  if (!encoded) throw InputError(path + ": cannot encode the image as PNG (" + (image.empty() ? "empty image" : "encoder failed") + ")");
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace humanpt::report
