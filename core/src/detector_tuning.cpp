#include <humanpt/detector_tuning.hpp>

#include <algorithm>

namespace humanpt {

const char* to_string(ThresholdMode m) {
  switch (m) {
    case ThresholdMode::Fixed: return "fixed";
    case ThresholdMode::Otsu: return "otsu";
    case ThresholdMode::Adaptive: return "adaptive";
    case ThresholdMode::BlockMedian: return "block_median";
  }
  return "?";
}

cv::Mat binarise(const cv::Mat& grey, const ThresholdMap& map) {
  cv::Mat out(grey.size(), CV_8UC1, cv::Scalar(0));
  if (map.empty() || grey.type() != CV_8UC1 || map.block_px <= 0) return out;
  const int flip = map.invert ? 255 : 0;
  for (int y = 0; y < grey.rows; ++y) {
    const int by = std::min(y / map.block_px, map.blocks_y - 1);
    const std::uint8_t* thr = map.thr.data() + static_cast<std::size_t>(by) * map.blocks_x;
    const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x) {
      const std::uint8_t t = thr[std::min(x / map.block_px, map.blocks_x - 1)];
      // 255 is "not searched": no grey level exceeds it, so those blocks stay background.
      o[x] = (g[x] ^ flip) > t ? 255 : 0;
    }
  }
  return out;
}

}  // namespace humanpt
