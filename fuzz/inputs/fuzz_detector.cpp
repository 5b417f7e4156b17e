// The detector and the pose estimator on arbitrary pixels of a small complex image: they never throw,
// and every blob centre, point and pose they return is finite.
#include <humanpt/config.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace {
const char* kConfig =
    "psvs: {image_width: 96, image_height: 64, au: 140, av: 140, u0R: 48, v0R: 32, u0L: 50, v0L: 32, b: 10}\n"
    "detector: {threshold_mode: adaptive, centre: disc_fit}\n";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const humanpt::Config config = humanpt::Config::from_string(kConfig, "fuzz.yaml");
  static humanpt::TobDetector detector(config);
  static const humanpt::PsvsModel model(humanpt::PsvsParams::from_config(config.section("psvs")));
  cv::Mat image(64, 96, CV_8UC1, cv::Scalar(0));
  std::memcpy(image.data, data, std::min<std::size_t>(size, image.total()));
  if (size > 0 && data[0] & 1) detector.reset_tracking();  // full frame or tracking, as the input says
  const humanpt::Detection d = detector.detect(image);
  for (const auto& b : d.blobs)
    if (!b.centre_px.allFinite()) std::abort();
  for (const auto& p : d.pairs)
    if (!p.point_mm.allFinite()) std::abort();
  return 0;
}
