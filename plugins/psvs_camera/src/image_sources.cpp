#include <humanpt/psvs/image_sources.hpp>

#include "config_items.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <opencv2/core/check.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <glob.h>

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

const char* const kImageExtensions[] = {".png",  ".jpg", ".jpeg", ".bmp", ".tif",
                                        ".tiff", ".pgm", ".ppm",  ".pnm"};

bool is_image_file(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::find(std::begin(kImageExtensions), std::end(kImageExtensions), ext) !=
         std::end(kImageExtensions);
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
    if (is_pattern(given)) {
      const auto matches = glob_files(resolved);
      if (matches.empty()) item.fail("pattern \"" + given + "\" matches no file");
      const bool relative = !fs::path(given).is_absolute() && !dir.empty();
      for (const auto& m : matches)
        files_.push_back({m, relative ? fs::path(m).lexically_relative(dir).string() : m});
    } else if (fs::is_directory(resolved)) {
      std::vector<std::string> names;
      for (const auto& e : fs::directory_iterator(resolved))
        if (e.is_regular_file() && is_image_file(e.path())) names.push_back(e.path().filename().string());
      if (names.empty())
        item.fail("folder \"" + given + "\" contains no image files (png jpg jpeg bmp tif tiff pgm ppm pnm)");
      std::sort(names.begin(), names.end());
      for (const auto& n : names)
        files_.push_back({(fs::path(resolved) / n).string(), (fs::path(given) / n).string()});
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
  const cv::Mat raw = fs::is_regular_file(e.path) ? cv::imread(e.path, cv::IMREAD_UNCHANGED) : cv::Mat();
  if (raw.empty()) {
    error_ = e.name + ": cannot read image (missing or not an image)";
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
  s.check_keys({"device", "fps", "bit_shift"});
  const ConfigNode device =
      s.require_child("device", "a camera index such as 0, or a device path such as /dev/video0");
  bit_shift_ = read_bit_shift(s);
  int index = -1;
  if (!device.yaml().IsScalar()) device.fail("expected a camera index or a device path");
  device_ = device.as<std::string>();
  const bool by_index = YAML::convert<int>::decode(device.yaml(), index);
  if (by_index && index < 0) device.fail("expected a camera index >= 0, got " + device_);

  const double fps = s.get<double>("fps", 0.0);
  if (s.has("fps") && !(fps > 0))
    s.child("fps").fail("expected a frame rate > 0, got " + std::to_string(fps));

  const bool opened = by_index ? capture_.open(index, cv::CAP_V4L2) : capture_.open(device_, cv::CAP_V4L2);
  if (!opened || !capture_.isOpened())
    throw InputError("camera " + device_ + ": cannot open (no such device, busy, or not a V4L2 camera)");
  capture_.set(cv::CAP_PROP_FRAME_WIDTH, width_px_);
  capture_.set(cv::CAP_PROP_FRAME_HEIGHT, height_px_);
  if (fps > 0) capture_.set(cv::CAP_PROP_FPS, fps);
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
