// The image source (psvs_camera `files`) on arbitrary bytes as an image file: every grab is Ok with an
// image of the configured size, or Error naming the file; nothing throws, nothing decodes a bomb.
#include <humanpt/config.hpp>
#include <humanpt/psvs/image_sources.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/humanpt_fuzz_image_" + std::to_string(::getpid()) + ".png";
  static const humanpt::Config config = humanpt::Config::from_string(
      "psvs: {image_width: 64, image_height: 48, au: 100, av: 100, u0R: 32, v0R: 24, u0L: 32, v0L: 24, b: 10}\n"
      "image_source: {files: [" + path + "]}\n", "fuzz.yaml");
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  humanpt::FileImageSource source(config);
  humanpt::Frame frame;
  const humanpt::GrabStatus st = source.grab(frame);
  if (st == humanpt::GrabStatus::Ok && (frame.image.cols != 64 || frame.image.rows != 48 || frame.image.type() != CV_8UC1))
    std::abort();
  if (st == humanpt::GrabStatus::Error && source.last_error().find(path) == std::string::npos) std::abort();
  return 0;
}
