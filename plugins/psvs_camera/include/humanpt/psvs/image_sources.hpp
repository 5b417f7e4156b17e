#pragma once
// The image sources of the psvs_camera plugin: image files, a video file, a V4L2 camera, and synthetic
// complex images from PsvsRenderer. Each reads the image size from the `psvs` section (required) and its
// own keys from the `image_source` section, strictly: an unknown key is a ConfigError naming it.
#include <humanpt/interfaces.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/tob_layout.hpp>

#include <opencv2/core/mat.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace humanpt {

class Config;

/// The check every real source applies to a captured image, converting it into a complex image
/// (CV_8UC1, width x height px):
/// - 8-bit grey is taken as is (copied); 8-bit BGR / BGRA is converted to its luminance;
/// - 16-bit (grey or colour) is refused unless bit_shift > 0, then each value becomes
///   min(255, value >> bit_shift) (8 for full 16-bit data, 4 for 12-bit data);
/// - any other depth or channel count, and any other size, is refused.
/// @return "" on success, else the reason (without the file name); `out` is then left untouched.
std::string to_complex_image(const cv::Mat& in, cv::Mat& out, int width, int height, int bit_shift);

/// Component `files`. Config:
///   image_source: {files: [file | folder | glob pattern, ...], loop: false, bit_shift: 0}
/// Relative paths are relative to the config file; Frame::name keeps the path as written. A folder
/// expands to its image files (png jpg jpeg bmp tif tiff pgm ppm pnm) sorted by name; a pattern to its
/// matches, sorted. Plain file names are not checked until they are read.
class FileImageSource final : public ImageSource {
 public:
  /// @throws ConfigError for a missing `files` key, a folder without images, a pattern matching nothing.
  explicit FileImageSource(const Config& config);
  explicit FileImageSource(const ComponentContext& ctx);

  /// Reads the next file. Error: last_error() is "<path>: <reason>", and the next grab() goes on with
  /// the next file. EndOfStream after the last file, unless loop (a loop stops after a whole pass in
  /// which no file could be read, rather than reporting the same errors for ever).
  GrabStatus grab(Frame& frame) override;
  std::string last_error() const override { return error_; }

 private:
  struct Entry {
    std::string path;  ///< resolved, to read
    std::string name;  ///< as written in the config
  };
  std::vector<Entry> files_;
  bool loop_ = false;
  int bit_shift_ = 0;
  int width_px_ = 0, height_px_ = 0;
  std::size_t next_ = 0;
  std::uint64_t index_ = 0;
  bool pass_had_frame_ = false;
  std::string error_;
};

/// Component `video`. Config: image_source: {video: path, bit_shift: 0} (path relative to the config file).
class VideoImageSource final : public ImageSource {
 public:
  /// @throws ConfigError on a bad key; InputError naming the file when it cannot be opened or no
  /// frame of it can be decoded.
  explicit VideoImageSource(const Config& config);
  explicit VideoImageSource(const ComponentContext& ctx);

  /// Next frame (stamp_s = index / fps when the file has a frame rate). Error: the frame fails the
  /// to_complex_image check. EndOfStream when no frame can be read any more.
  GrabStatus grab(Frame& frame) override;
  std::string last_error() const override { return error_; }

 private:
  cv::VideoCapture capture_;
  cv::Mat first_;  // decoded when opened, to tell a video from any other file
  std::string name_;
  int bit_shift_ = 0;
  int width_px_ = 0, height_px_ = 0;
  double fps_ = 0;
  std::uint64_t index_ = 0;
  std::string error_;
};

/// Component `camera`, through OpenCV's V4L2 backend. Config (configs/camera_example.yaml):
///   image_source: {device: 0 | "/dev/videoN", fps: Hz, exposure: driver units (V4L2: 100 us),
///                  auto_exposure: bool, gain: driver units, bit_shift: 0}
/// fps, exposure, auto_exposure and gain are optional (absent: the camera's own setting). The capture
/// size is set to psvs.image_width x image_height and must be what the camera gives. Every setting is
/// applied through OpenCV's capture properties and reported back, as the camera accepted it, in one
/// line on stderr and in settings().
class CameraImageSource final : public ImageSource {
 public:
  /// @throws ConfigError on a bad key or value (checked before the device is opened); InputError
  /// naming the device when it cannot be opened or does not give the psvs image size.
  explicit CameraImageSource(const Config& config);
  explicit CameraImageSource(const ComponentContext& ctx);

  /// Next frame, stamped in seconds since the camera was opened. Error: "camera <device>: no frame",
  /// or the frame fails the to_complex_image check.
  GrabStatus grab(Frame& frame) override;
  std::string last_error() const override { return error_; }
  /// "camera <device>: WxH, fps F (asked A), exposure E (asked ...), auto exposure X, gain G (asked ...)".
  const std::string& settings() const { return settings_; }

 private:
  cv::VideoCapture capture_;
  std::string device_, settings_;
  int bit_shift_ = 0;
  int width_px_ = 0, height_px_ = 0;
  std::chrono::steady_clock::time_point opened_;
  std::uint64_t index_ = 0;
  std::string error_;
};

/// Component `synthetic`: renders the TOB with PsvsRenderer. Config:
///   image_source: {poses: [[x, y, z, yaw, pitch, roll], ...], frames: N, loop: false}
/// poses are ^C T_G as state vectors (mm, deg, R = Rz Ry Rx); frame k shows pose (k mod frames) mod
/// the number of poses; frames defaults to the number of poses. Also reads the `render` (optional),
/// `psvs` (required) and `tob` (optional) sections. Frame k is rendered with frame_seed = k, so each
/// frame has its own noise.
class SyntheticImageSource final : public ImageSource {
 public:
  /// @throws ConfigError naming the key.
  explicit SyntheticImageSource(const Config& config);
  explicit SyntheticImageSource(const ComponentContext& ctx);

  /// Ok with a new image; EndOfStream after `frames` frames unless loop. Never Error.
  GrabStatus grab(Frame& frame) override;
  std::string last_error() const override { return {}; }

  const PsvsRenderer& renderer() const { return renderer_; }
  const TobLayout& layout() const { return layout_; }
  const std::vector<Pose>& poses() const { return poses_; }
  /// ^C T_G and the disc truth (A, B, C) of the last frame grabbed.
  const Pose& last_pose() const { return last_pose_; }
  const std::vector<DiscTruth>& last_truth() const { return last_truth_; }

 private:
  PsvsRenderer renderer_;
  TobLayout layout_;
  std::vector<Pose> poses_;
  std::uint64_t frames_ = 0;
  bool loop_ = false;
  std::uint64_t next_ = 0;
  Pose last_pose_ = Pose::Identity();
  std::vector<DiscTruth> last_truth_;
};

}  // namespace humanpt
