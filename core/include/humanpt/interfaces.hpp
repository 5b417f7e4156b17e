#pragma once
// The four plugin roles. Each is small, non-copyable and owned by the host, which drives the lifecycle:
// construct (configure) -> use inside the loop (status results, no exceptions expected) -> destroy.
#include <humanpt/features.hpp>
#include <humanpt/geometry.hpp>

#include <opencv2/core/mat.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace humanpt {

class NonCopyable {
 public:
  NonCopyable() = default;
  NonCopyable(const NonCopyable&) = delete;
  NonCopyable& operator=(const NonCopyable&) = delete;
  virtual ~NonCopyable() = default;
};

class SimulatedScene;
class SimulatedRobot;
class ArmKinematics;
class DetectorTuning;
class RobotLink;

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
  /// Non-null for simulated sources (their capability interface); real cameras return nullptr.
  virtual SimulatedScene* simulated_scene() { return nullptr; }
};

/// Role 2: finds the six blobs, pairs them and triangulates the three sources (camera frame).
class FeatureDetector : public NonCopyable {
 public:
  virtual Detection detect(const cv::Mat& image) = 0;
  /// Forget the tracking state; the next detect() searches the full frame.
  virtual void reset_tracking() {}
  /// Non-null for detectors whose segmentation may be changed while the loop runs (capability
  /// interface, detector_tuning.hpp); others return nullptr.
  virtual DetectorTuning* tuning() { return nullptr; }
};

/// Role 3: the TOB pose ^C T_G from a detection.
class PoseEstimator : public NonCopyable {
 public:
  virtual PoseResult estimate(const Detection& detection) = 0;
};

/// Flange velocity screw, expressed in the flange frame F: mm/s and rad/s.
struct FlangeTwist {
  Vec3 v_mm_s{0, 0, 0};
  Vec3 w_rad_s{0, 0, 0};
};

/// What the robot reports once per control period.
struct RobotState {
  Pose wTf = Pose::Identity();  ///< ^W T_F, mm
  double stamp_s = 0;           ///< robot time of this state
  std::vector<double> q_rad;    ///< joint angles, when the robot reports them
  std::uint32_t flags = 0;      ///< RobotFlag bits
};

enum RobotFlag : std::uint32_t {
  kNearJointLimit = 1u << 0,   ///< a joint is within its warning margin of a limit
  kNearSingularity = 1u << 1,  ///< the damped least squares is damping (small manipulability)
  kSpeedClamped = 1u << 2,     ///< the last command exceeded a limit and was scaled down
  kStaleState = 1u << 3,       ///< the state is older than one period: the link delivered no new report
};

enum class RobotStatus { Ok, Warning, Fault };

/// Role 4: a robot that takes one flange velocity command per control period (the ALTER cycle).
/// Lifecycle: start() -> { read(); command(); } per period -> stop(). Inside the loop nothing throws.
class RobotInterface : public NonCopyable {
 public:
  virtual RobotStatus start() = 0;
  /// The state at the start of the current period.
  virtual RobotStatus read(RobotState& state) = 0;
  /// Holds the twist for one control period, then returns (a simulator advances its time by one
  /// period). The implementation clamps to its own speed limits, whatever it is given.
  virtual RobotStatus command(const FlangeTwist& fV) = 0;
  /// Brings the robot to rest. Safe to call more than once.
  virtual void stop() = 0;
  virtual double period_s() const = 0;
  virtual std::string last_error() const = 0;
  /// Non-null for simulated robots (their capability interface); real robots return nullptr.
  virtual SimulatedRobot* simulated_robot() { return nullptr; }
  /// Non-null for robots that offer their arm's kinematics (capability interface): the host checks a
  /// path's reachability with it before anything moves. A robot without it returns nullptr.
  virtual const ArmKinematics* arm_kinematics() const { return nullptr; }
  /// Non-null for robots reached over a link (capability interface, robot_link.hpp: the serial line's
  /// or the socket's counters for the operator's window). An in-process robot returns nullptr.
  virtual const RobotLink* link() const { return nullptr; }
};

/// Capability of a robot whose kinematics the host may use without moving it (the dry run of a replay).
/// Frames: W world (the frame of RobotState::wTf), F flange; joint vectors in rad, in the robot's order.
class ArmKinematics {
 public:
  using JointVector = Eigen::VectorXd;
  virtual int joint_count() const = 0;
  /// ^W T_F at joint angles q.
  virtual Pose forward(const JointVector& q_rad) const = 0;
  /// Joint angles reaching ^W T_F, started from `seed` (staying on its branch where it can).
  /// @return nullopt when the pose is out of reach or only reachable outside the joint limits.
  virtual std::optional<JointVector> inverse(const Pose& wTf, const JointVector& seed_rad) const = 0;
  /// Smallest distance of a joint to its limit, rad (negative when outside).
  virtual double limit_margin_rad(const JointVector& q_rad) const = 0;
  /// The arm's manipulability at q (unit documented by the robot; 0 at a singularity).
  virtual double manipulability(const JointVector& q_rad) const = 0;

 protected:
  ~ArmKinematics() = default;
};

/// Capability of a simulated robot: it can be put in a given flange pose at rest (inverse kinematics),
/// as the operator would bring the real arm there before starting.
class SimulatedRobot {
 public:
  /// @return false when the pose is not reachable within the joint limits.
  virtual bool place_flange(const Pose& wTf) = 0;

 protected:
  ~SimulatedRobot() = default;
};

/// Ground truth a simulated image source knows about the frame it just produced.
struct SceneTruth {
  bool valid = false;
  double t_s = 0;
  Pose wTg = Pose::Identity();      ///< the TOB
  Pose wTp = Pose::Identity();      ///< the driver tip frame (= wTg when no tip is configured)
  std::array<bool, 3> visible{};    ///< source A, B, C lit and in view of both virtual cameras
};

/// Capability of a simulated image source (probed with ImageSource::simulated_scene()): the host tells
/// it where the camera is before each grab and reads back the truth after it.
class SimulatedScene {
 public:
  virtual void set_camera(const Pose& wTc, double t_s) = 0;
  virtual SceneTruth truth() const = 0;
  /// The simulated operator has finished the path.
  virtual bool finished() const = 0;
  /// The ideal path of the recorded point (tip, or G without a tip), for the path-deviation score.
  virtual std::vector<Vec3> ideal_path() const = 0;
  /// ^W T_G at the start, so that a simulated robot can be placed looking at it.
  virtual Pose initial_tob() const = 0;

 protected:
  ~SimulatedScene() = default;
};

}  // namespace humanpt
