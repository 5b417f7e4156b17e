#pragma once
// The four plugin roles. Each is small, non-copyable and owned by the host, which drives the lifecycle:
// construct (configure) -> use inside the loop (status results, no exceptions expected) -> destroy.
#include <humanpt/features.hpp>
#include <humanpt/geometry.hpp>

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>

namespace humanpt {

class NonCopyable {
 public:
  NonCopyable() = default;
  NonCopyable(const NonCopyable&) = delete;
  NonCopyable& operator=(const NonCopyable&) = delete;
  virtual ~NonCopyable() = default;
};

/// One complex image: 8-bit grey, CV_8UC1, of the configured size.
struct Frame {
  cv::Mat image;
  double stamp_s = 0;
  std::uint64_t index = 0;
  std::string name;  ///< file path, device or "synthetic"
};

enum class GrabStatus { Ok, EndOfStream, Error };

/// Role 1: delivers complex images.
class ImageSource : public NonCopyable {
 public:
  /// Next frame. On Error, last_error() says why (file, reason); the frame is left untouched.
  virtual GrabStatus grab(Frame& frame) = 0;
  virtual std::string last_error() const = 0;
};

/// Role 2: finds the six blobs, pairs them and triangulates the three sources (camera frame).
class FeatureDetector : public NonCopyable {
 public:
  virtual Detection detect(const cv::Mat& image) = 0;
  /// Forget the tracking state; the next detect() searches the full frame.
  virtual void reset_tracking() {}
};

/// Role 3: the TOB pose ^C T_G from a detection.
class PoseEstimator : public NonCopyable {
 public:
  virtual PoseResult estimate(const Detection& detection) = 0;
};

/// Flange velocity screw, in the flange frame F: mm/s and rad/s.
struct FlangeTwist {
  Vec3 v_mm_s{0, 0, 0};
  Vec3 w_rad_s{0, 0, 0};
};

struct RobotState {
  Pose wTf = Pose::Identity();  ///< ^W T_F
  double stamp_s = 0;
};

enum class RobotStatus { Ok, Warning, Fault };

/// Role 4 (first draft; the simulator step completes it): a robot that takes flange velocity commands.
class RobotInterface : public NonCopyable {
 public:
  virtual RobotStatus start() = 0;
  virtual RobotStatus read(RobotState& state) = 0;
  /// Applies one control period of the twist; the implementation clamps it to its own limits.
  virtual RobotStatus command(const FlangeTwist& fV) = 0;
  virtual void stop() = 0;
  virtual double period_s() const = 0;
  virtual std::string last_error() const = 0;
};

}  // namespace humanpt
