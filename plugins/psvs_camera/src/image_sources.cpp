#include <humanpt/psvs/image_sources.hpp>

#include "config_items.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/image_files.hpp>
#include <humanpt/log.hpp>
#include <humanpt/numbers.hpp>

#include <opencv2/core/check.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <glob.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace humanpt {
namespace {

const Config& config_of(const ComponentContext& ctx) {
  if (!ctx.config) throw std::invalid_argument("psvs_camera: component created without a config");
  return *ctx.config;
}

std::string size_text(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

// A capture property as the driver reported it (OpenCV gives -1 or 0 for one it does not support).
std::string format_setting(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

int read_bit_shift(const ConfigNode& section) {
  const int shift = section.get<int>("bit_shift", 0);
  if (shift < 0 || shift > 15)
    section.child("bit_shift")
        .fail("expected an integer in [0, 15] (8 for 16-bit data, 4 for 12-bit), got " +
              std::to_string(shift));
  return shift;
}

/// The image size every source must deliver (the psvs section is required).
PsvsParams image_params(const Config& config) { return PsvsParams::from_config(config.section("psvs")); }


// ---- image size from the file header, before any decoding ----
// OpenCV 4.6 has no header-only read (cv::ImageCollection came later), and imread refuses only images
// above 2^30 pixels, by throwing: a 20000x20000 PNG is decoded in full (471 MB) before its size is seen.
// The formats of the image-file list are read here: their size fields sit in the first bytes.

struct HeaderSize {
  std::string error;  ///< "" when width/height are known
  long long width = 0, height = 0;
};

std::uint32_t be(const unsigned char* p, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}
std::uint32_t le(const unsigned char* p, int n) {
  std::uint32_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

HeaderSize png_size(const std::string& b) {
  // signature, then the IHDR chunk: length, "IHDR", width, height (big-endian)
  if (b.size() < 24 || b.compare(12, 4, "IHDR") != 0) return {"truncated or malformed PNG header"};
  const auto* u = reinterpret_cast<const unsigned char*>(b.data());
  return {"", be(u + 16, 4), be(u + 20, 4)};
}

HeaderSize jpeg_size(std::ifstream& in) {
  // Segments from SOI: FF <marker> <length> ...; the frame header (SOFn) holds height, width.
  in.seekg(2);
  for (int segments = 0; segments < 10000; ++segments) {
    int c = in.get();
    if (c != 0xFF) return {"malformed JPEG (no frame header found)"};
    while (c == 0xFF) c = in.get();  // fill bytes
    if (c == EOF) break;
    if (c == 0xD8 || c == 0x01 || (c >= 0xD0 && c <= 0xD7)) continue;  // no length
    if (c == 0xD9 || c == 0xDA) return {"JPEG without a frame header before its scan"};
    unsigned char len[2];
    if (!in.read(reinterpret_cast<char*>(len), 2)) break;
    const std::uint32_t n = be(len, 2);
    if (n < 2) return {"malformed JPEG segment length"};
    const bool sof = c >= 0xC0 && c <= 0xCF && c != 0xC4 && c != 0xC8 && c != 0xCC;
    if (sof) {
      unsigned char f[5];
      if (!in.read(reinterpret_cast<char*>(f), 5)) break;
      return {"", be(f + 3, 2), be(f + 1, 2)};
    }
    in.seekg(n - 2, std::ios::cur);
  }
  return {"truncated JPEG (no frame header found)"};
}

HeaderSize bmp_size(const std::string& b) {
  if (b.size() < 26) return {"truncated BMP header"};
  const auto* u = reinterpret_cast<const unsigned char*>(b.data());
  const std::uint32_t dib = le(u + 14, 4);
  if (dib == 12) return {"", le(u + 18, 2), le(u + 20, 2)};  // OS/2 BITMAPCOREHEADER
  const auto w = static_cast<std::int32_t>(le(u + 18, 4)), h = static_cast<std::int32_t>(le(u + 22, 4));
  return {"", std::llabs(w), std::llabs(h)};  // negative height: top-down rows
}

HeaderSize pnm_size(const std::string& b) {
  // "P5 <width> <height> ..." with blanks and '#' comments between the fields.
  std::size_t i = 2;
  long long v[2] = {0, 0};
  for (long long& x : v) {
    for (;;) {
      while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(static_cast<unsigned char>(b[i]))) return {"truncated or malformed PNM header"};
    for (int digits = 0; i < b.size() && std::isdigit(static_cast<unsigned char>(b[i])); ++i)
      if (++digits <= 12) x = x * 10 + (b[i] - '0');
  }
  return {"", v[0], v[1]};
}

HeaderSize tiff_size(std::ifstream& in, bool big_endian) {
  auto read = [&](std::uint64_t at, int n) -> std::optional<std::uint32_t> {
    unsigned char buf[4];
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    if (!in.read(reinterpret_cast<char*>(buf), n)) return std::nullopt;
    return big_endian ? be(buf, n) : le(buf, n);
  };
  const auto ifd = read(4, 4);
  const auto count = ifd ? read(*ifd, 2) : std::nullopt;
  if (!count) return {"truncated TIFF header"};
  long long w = -1, h = -1;
  for (std::uint32_t k = 0; k < *count && k < 4096; ++k) {
    const std::uint64_t e = *ifd + 2 + 12ull * k;
    const auto tag = read(e, 2), type = read(e + 2, 2);
    if (!tag || !type) return {"truncated TIFF directory"};
    if (*tag != 256 && *tag != 257) continue;
    const auto value = read(e + 8, *type == 3 ? 2 : 4);  // SHORT or LONG, left-justified in the field
    if (!value) return {"truncated TIFF directory"};
    (*tag == 256 ? w : h) = *value;
  }
  if (w < 0 || h < 0) return {"TIFF without ImageWidth/ImageLength"};
  return {"", w, h};
}

/// Width and height of a PNG, JPEG, BMP, PNM or TIFF file from its header; an error for anything else.
HeaderSize header_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {"cannot open"};
  std::string b(64, '\0');
  in.read(b.data(), static_cast<std::streamsize>(b.size()));
  b.resize(static_cast<std::size_t>(in.gcount()));
  in.clear();
  if (b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return png_size(b);
  if (b.size() >= 3 && b.compare(0, 3, "\xFF\xD8\xFF") == 0) return jpeg_size(in);
  if (b.compare(0, 2, "BM") == 0) return bmp_size(b);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return pnm_size(b);
  if (b.compare(0, 4, std::string("II*\0", 4)) == 0) return tiff_size(in, false);
  if (b.compare(0, 4, std::string("MM\0*", 4)) == 0) return tiff_size(in, true);
  return {"not a PNG, JPEG, BMP, PNM or TIFF image"};
}

bool is_pattern(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::vector<std::string> glob_files(const std::string& pattern) {
  glob_t g{};
  std::vector<std::string> out;
  if (glob(pattern.c_str(), 0, nullptr, &g) == 0)  // glob sorts its matches
    for (std::size_t i = 0; i < g.gl_pathc; ++i)
      if (fs::is_regular_file(g.gl_pathv[i])) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  return out;
}

}  // namespace

std::string to_complex_image(const cv::Mat& in, cv::Mat& out, int width, int height, int bit_shift) {
  if (in.empty()) return "empty image";
  const int depth = in.depth(), channels = in.channels();
  if (depth != CV_8U && depth != CV_16U)
    return "unsupported pixel type " + cv::typeToString(in.type()) +
           " (expected 8-bit grey or colour, or 16-bit with image_source.bit_shift)";
  if (depth == CV_16U && bit_shift <= 0)
    return "16-bit image (" + cv::typeToString(in.type()) +
           "): set image_source.bit_shift to scale it to 8 bits (8 for full 16-bit data, 4 for 12-bit data)";
  if (bit_shift > 15) return "bit_shift " + std::to_string(bit_shift) + " out of range [0, 15]";
  if (channels != 1 && channels != 3 && channels != 4)
    return "unsupported channel count " + std::to_string(channels) + " (expected 1 grey, 3 BGR or 4 BGRA)";
  if (in.cols != width || in.rows != height)
    return "image is " + size_text(in.cols, in.rows) +
           " px, expected psvs.image_width x image_height = " + size_text(width, height) + " px";

  cv::Mat grey;
  if (channels == 1)
    grey = in;
  else
    cv::cvtColor(in, grey, channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  if (depth == CV_8U) {
    grey.copyTo(out);  // a copy: a capture device may reuse the buffer of `in`
    return "";
  }
  cv::Mat result(height, width, CV_8UC1);
  for (int j = 0; j < height; ++j) {
    const std::uint16_t* src = grey.ptr<std::uint16_t>(j);
    std::uint8_t* dst = result.ptr<std::uint8_t>(j);
    for (int i = 0; i < width; ++i) dst[i] = static_cast<std::uint8_t>(std::min(255, src[i] >> bit_shift));
  }
  out = result;
  return "";
}

// ---------------------------------------------------------------------------------------------

FileImageSource::FileImageSource(const ComponentContext& ctx) : FileImageSource(config_of(ctx)) {}

FileImageSource::FileImageSource(const Config& config) {
  const PsvsParams psvs = image_params(config);
  width_px_ = psvs.image_width;
  height_px_ = psvs.image_height;
  const ConfigNode s = config.section("image_source");
  s.check_keys({"files", "loop", "bit_shift"});
  loop_ = s.get<bool>("loop", false);
  bit_shift_ = read_bit_shift(s);

  const ConfigNode list = s.require_child("files", "a list of image files, folders or glob patterns");
  const std::string dir = config.directory();
  for (const ConfigNode& item :
       detail::list_items(list, "a file, folder or glob pattern, or a list of them")) {
    const std::string given = item.as<std::string>();
    const std::string resolved = config.resolve_path(given);
    // A name that exists is taken literally before it is tried as a pattern ("scan[1].png").
    const bool exists = fs::exists(resolved);
    if (exists && fs::is_directory(resolved)) {
      const std::vector<std::string> names = image_files_in(resolved);
      if (names.empty()) item.fail("folder \"" + given + "\" contains no image files (" + image_extensions_text() + ")");
      for (const auto& n : names)
        files_.push_back({(fs::path(resolved) / n).string(), (fs::path(given) / n).string()});
    } else if (!exists && is_pattern(given)) {
      const auto matches = glob_files(resolved);
      if (matches.empty()) item.fail("no file \"" + given + "\", and as a pattern it matches no file");
      const bool relative = !fs::path(given).is_absolute() && !dir.empty();
      for (const auto& m : matches)
        files_.push_back({m, relative ? fs::path(m).lexically_relative(dir).string() : m});
    } else {
      files_.push_back({resolved, given});  // checked when read, so one bad file does not stop a run
    }
  }
  if (files_.empty()) list.fail("expected at least one file, folder or glob pattern");
}

GrabStatus FileImageSource::grab(Frame& frame) {
  if (next_ == files_.size()) {
    if (!loop_ || !pass_had_frame_) return GrabStatus::EndOfStream;
    next_ = 0;
    pass_had_frame_ = false;
  }
  const Entry& e = files_[next_++];
  const std::uint64_t index = index_++;
  // Checked first: imread would also print a warning on stderr for a missing file.
  if (!fs::is_regular_file(e.path)) {
    error_ = e.name + ": cannot read image (missing or not an image)";
    return GrabStatus::Error;
  }
  // The size from the header, before decoding: an image bomb is refused without allocating it.
  const HeaderSize hs = header_size(e.path);
  if (!hs.error.empty()) {
    error_ = e.name + ": cannot read image (" + hs.error + ")";
    return GrabStatus::Error;
  }
  if (hs.width != width_px_ || hs.height != height_px_) {
    error_ = e.name + ": image is " + std::to_string(hs.width) + "x" + std::to_string(hs.height) +
             " px (its header; not decoded), expected psvs.image_width x image_height = " +
             size_text(width_px_, height_px_) + " px";
    return GrabStatus::Error;
  }
  cv::Mat raw;
  try {
    raw = cv::imread(e.path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& x) {  // a corrupt file: this image fails, the batch goes on
    error_ = e.name + ": cannot decode image: " + x.err;
    return GrabStatus::Error;
  }
  if (raw.empty()) {
    error_ = e.name + ": cannot read image (corrupt or truncated data)";
    return GrabStatus::Error;
  }
  cv::Mat image;
  const std::string why = to_complex_image(raw, image, width_px_, height_px_, bit_shift_);
  if (!why.empty()) {
    error_ = e.name + ": " + why;
    return GrabStatus::Error;
  }
  pass_had_frame_ = true;
  frame.image = image;
  frame.index = index;
  frame.stamp_s = 0;  // files carry no time
  frame.name = e.name;
  return GrabStatus::Ok;
}

// ---------------------------------------------------------------------------------------------

VideoImageSource::VideoImageSource(const ComponentContext& ctx) : VideoImageSource(config_of(ctx)) {}

VideoImageSource::VideoImageSource(const Config& config) {
  const PsvsParams psvs = image_params(config);
  width_px_ = psvs.image_width;
  height_px_ = psvs.image_height;
  const ConfigNode s = config.section("image_source");
  s.check_keys({"video", "bit_shift"});
  name_ = s.require<std::string>("video");
  bit_shift_ = read_bit_shift(s);
  const std::string path = config.resolve_path(name_);
  const std::string shown = path == name_ ? name_ : name_ + " (" + path + ")";
  // Checked first: OpenCV's own message for a missing file is only a warning on stderr.
  if (!fs::is_regular_file(path)) throw InputError("video " + shown + ": no such file");
  if (!capture_.open(path) || !capture_.isOpened())
    throw InputError("video " + shown + ": cannot open (not a video, or no decoder for it)");
  // Some backends "open" any file; only a decoded frame shows that it is a video.
  if (!capture_.read(first_) || first_.empty())
    throw InputError("video " + shown + ": no frame could be decoded (not a video, or no decoder for it)");
  fps_ = capture_.get(cv::CAP_PROP_FPS);
  logging::info("video " + name_ + ": " + std::to_string(first_.cols) + "x" + std::to_string(first_.rows) + ", " +
                format_setting(fps_) + " fps");
}

GrabStatus VideoImageSource::grab(Frame& frame) {
  cv::Mat raw;
  if (!first_.empty()) std::swap(raw, first_);
  else if (!capture_.read(raw) || raw.empty()) return GrabStatus::EndOfStream;
  const std::uint64_t index = index_++;
  cv::Mat image;
  const std::string why = to_complex_image(raw, image, width_px_, height_px_, bit_shift_);
  if (!why.empty()) {
    error_ = name_ + ": frame " + std::to_string(index) + ": " + why;
    return GrabStatus::Error;
  }
  frame.image = image;
  frame.index = index;
  frame.stamp_s = fps_ > 0 ? static_cast<double>(index) / fps_ : 0.0;
  frame.name = name_;
  return GrabStatus::Ok;
}

// ---------------------------------------------------------------------------------------------

CameraImageSource::CameraImageSource(const ComponentContext& ctx) : CameraImageSource(config_of(ctx)) {}

CameraImageSource::CameraImageSource(const Config& config) {
  const PsvsParams psvs = image_params(config);
  width_px_ = psvs.image_width;
  height_px_ = psvs.image_height;
  const ConfigNode s = config.section("image_source");
  s.check_keys({"device", "fps", "bit_shift", "exposure", "auto_exposure", "gain"});
  const ConfigNode device =
      s.require_child("device", "a camera index such as 0, or a device path such as /dev/video0");
  bit_shift_ = read_bit_shift(s);
  int index = -1;
  if (!device.yaml().IsScalar()) device.fail("expected a camera index or a device path");
  device_ = device.as<std::string>();
  const bool by_index = YAML::convert<int>::decode(device.yaml(), index);
  if (by_index && index < 0) device.fail("expected a camera index >= 0, got " + device_);

  // Every key is checked before the device is touched: a typo is a config error, not a camera error.
  const auto number = [&](const char* key, const NumberRange& range, const char* what) {
    const double v = s.get<double>(key, 0.0);
    if (s.has(key) && !number_problem(v, range).empty())
      s.child(key).fail(std::string("expected ") + what + " " + range.describe() + ", got " + std::to_string(v));
    return s.has(key) ? std::optional<double>(v) : std::nullopt;
  };
  const auto fps = number("fps", NumberRange::positive(1000), "a frame rate in Hz,");
  const auto exposure = number("exposure", NumberRange::positive(1e7), "an exposure in the driver's units (V4L2: 100 us),");
  const auto gain = number("gain", NumberRange::closed(0, 1e4), "a gain in the driver's units,");
  const std::optional<bool> auto_exposure = s.has("auto_exposure") ? std::optional<bool>(s.get<bool>("auto_exposure", true)) : std::nullopt;
  if (exposure && auto_exposure && *auto_exposure)
    s.child("exposure").fail("an exposure is set but auto_exposure is true: remove one of them");

  const bool opened = by_index ? capture_.open(index, cv::CAP_V4L2) : capture_.open(device_, cv::CAP_V4L2);
  if (!opened || !capture_.isOpened())
    throw InputError("camera " + device_ + ": cannot open (no such device, busy, or not a V4L2 camera)");
  capture_.set(cv::CAP_PROP_FRAME_WIDTH, width_px_);
  capture_.set(cv::CAP_PROP_FRAME_HEIGHT, height_px_);
  const int got_w = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
  const int got_h = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (got_w != width_px_ || got_h != height_px_)
    throw InputError("camera " + device_ + ": asked for " + std::to_string(width_px_) + "x" + std::to_string(height_px_) +
                     " (psvs.image_width x image_height), the camera gives " + std::to_string(got_w) + "x" +
                     std::to_string(got_h) + ": set psvs to a mode the camera has");
  // OpenCV's V4L2 backend: CAP_PROP_AUTO_EXPOSURE 1 = manual, 3 = aperture priority (automatic).
  if (exposure || (auto_exposure && !*auto_exposure)) capture_.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);
  if (auto_exposure && *auto_exposure) capture_.set(cv::CAP_PROP_AUTO_EXPOSURE, 3);
  if (exposure) capture_.set(cv::CAP_PROP_EXPOSURE, *exposure);
  if (gain) capture_.set(cv::CAP_PROP_GAIN, *gain);
  if (fps) capture_.set(cv::CAP_PROP_FPS, *fps);
  // What the camera accepted, next to what was asked: drivers round or ignore settings silently.
  const auto asked = [](const std::optional<double>& v) {
    return v ? " (asked " + format_setting(*v) + ")" : std::string(" (not set)");
  };
  settings_ = "camera " + device_ + ": " + std::to_string(got_w) + "x" + std::to_string(got_h) + ", fps " +
              format_setting(capture_.get(cv::CAP_PROP_FPS)) + asked(fps) + ", exposure " +
              format_setting(capture_.get(cv::CAP_PROP_EXPOSURE)) + asked(exposure) + ", auto exposure " +
              format_setting(capture_.get(cv::CAP_PROP_AUTO_EXPOSURE)) + ", gain " +
              format_setting(capture_.get(cv::CAP_PROP_GAIN)) + asked(gain);
  logging::info(settings_);
  opened_ = std::chrono::steady_clock::now();
}

GrabStatus CameraImageSource::grab(Frame& frame) {
  cv::Mat raw;
  if (!capture_.read(raw) || raw.empty()) {
    error_ = "camera " + device_ + ": no frame";
    return GrabStatus::Error;
  }
  const std::uint64_t index = index_++;
  cv::Mat image;
  const std::string why = to_complex_image(raw, image, width_px_, height_px_, bit_shift_);
  if (!why.empty()) {
    error_ = "camera " + device_ + ": " + why;
    return GrabStatus::Error;
  }
  frame.image = image;
  frame.index = index;
  frame.stamp_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  frame.name = device_;
  return GrabStatus::Ok;
}

// ---------------------------------------------------------------------------------------------

SyntheticImageSource::SyntheticImageSource(const ComponentContext& ctx)
    : SyntheticImageSource(config_of(ctx)) {}

SyntheticImageSource::SyntheticImageSource(const Config& config)
    : renderer_(PsvsModel(image_params(config)), RenderOptions::from_config(config.section("render"))),
      layout_(TobLayout::from_config(config.section("tob"))) {
  const ConfigNode s = config.section("image_source");
  s.check_keys({"poses", "frames", "loop"});
  const ConfigNode list =
      s.require_child("poses", "a list of ^C T_G states [x, y, z, yaw, pitch, roll] (mm, deg)");
  if (!list.yaml().IsSequence() || list.yaml().size() == 0)
    list.fail("expected a non-empty list of [x, y, z, yaw, pitch, roll] (mm, deg)");
  for (std::size_t i = 0; i < list.yaml().size(); ++i) {
    poses_.push_back(from_state(detail::list_item(list, i).as<StateVector>()));
  }
  const int frames = s.get<int>("frames", static_cast<int>(poses_.size()));
  if (frames < 1) s.child("frames").fail("expected a frame count >= 1, got " + std::to_string(frames));
  frames_ = static_cast<std::uint64_t>(frames);
  loop_ = s.get<bool>("loop", false);
}

GrabStatus SyntheticImageSource::grab(Frame& frame) {
  if (!loop_ && next_ >= frames_) return GrabStatus::EndOfStream;
  const std::uint64_t index = next_++;
  last_pose_ = poses_[(index % frames_) % poses_.size()];
  cv::Mat image;  // a new buffer per frame: the caller may keep the previous one
  last_truth_ = renderer_.render(tob_discs(layout_, last_pose_), image, index);
  frame.image = image;
  frame.index = index;
  frame.stamp_s = 0;
  frame.name = "synthetic";
  return GrabStatus::Ok;
}

}  // namespace humanpt
