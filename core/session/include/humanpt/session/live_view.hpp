#pragma once
// What a running teach loop shows a window: the latest cycle (complex image, detection, pose, readouts)
// in a lock-protected slot, and a bounded history of plot points. The loop never waits for the window:
// it fills a new snapshot only when the window has taken the last one (frames are dropped while the
// view is slow), and the history drops its oldest points when nobody drains it.
#include <humanpt/detector_tuning.hpp>
#include <humanpt/features.hpp>
#include <humanpt/robot_link.hpp>
#include <humanpt/servo.hpp>
#include <humanpt/supervisor.hpp>

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace humanpt {

/// One cycle's numbers, for the readouts and the plot strip.
struct CycleReadout {
  double t_s = 0;                  ///< the robot's time since the start
  std::uint64_t cycle = 0, samples = 0;
  double wall_period_s = 0;        ///< wall time from the previous cycle's start to this one's
  double jitter_s = 0;             ///< standard deviation of wall_period_s over the last 100 cycles
  int sources = 0;                 ///< paired sources found (0..3)
  Tracking tracking = Tracking::Lost;
  double error_mm = 0, error_deg = 0;  ///< servo error |D - G| (the last full or partial view)
  double cmd_linear_mm_s = 0, cmd_angular_deg_s = 0;        ///< sent this cycle
  double flange_linear_mm_s = 0, flange_angular_deg_s = 0;  ///< measured from ^W T_F over the last period
  double limit_linear_mm_s = 0, limit_angular_deg_s = 0;    ///< the effective limits (scale x maxima)
  std::uint32_t robot_flags = 0;   ///< RobotFlag bits of the last read
  std::uint64_t robot_warnings = 0, source_errors = 0, lost_events = 0;
  bool recording = true, servo_paused = false, jogging = false;
  // The settings in force this cycle.
  double dz_mm = 0;
  int record_every = 0;
  LossBehaviour on_loss = LossBehaviour::StopOnCurrentLocation;
  bool position_only = true;
  bool has_tuning = false;         ///< the detector accepts segmentation changes
  SegmentationSettings segmentation;
};

/// The latest cycle, as a window draws it.
struct LiveSnapshot {
  CycleReadout r;
  cv::Mat image;                     ///< the complex image (a copy, CV_8UC1)
  Detection detection;
  PoseResult pose;
  std::vector<RejectedBlob> rejected;
  ThresholdMap thresholds;
  Pose wTf = Pose::Identity(), wTc = Pose::Identity();
  std::string last_robot_warning, last_source_error, tuning_error;
  /// The robot's link after this cycle's command (RobotLink), copied with the snapshot; nullopt when
  /// the robot has none (the in-process simulator).
  std::optional<RobotLinkState> link;
};

class SnapshotSlot {
 public:
  /// Loop side: true when the window took the last snapshot (or none was published): worth a copy.
  bool wanted() const;
  /// Loop side: the new latest snapshot (replaces an untaken one).
  void publish(std::shared_ptr<const LiveSnapshot> s);
  /// Loop side, every cycle: a plot point (the oldest are dropped beyond `history_max`).
  void add_point(const CycleReadout& r);
  /// Window side: the latest snapshot if a new one arrived since the last take, else null.
  std::shared_ptr<const LiveSnapshot> take();
  /// Window side: the plot points since the last drain, oldest first.
  std::vector<CycleReadout> drain_points();
  std::uint64_t published() const;  ///< snapshots published so far

  static constexpr std::size_t history_max = 4096;

 private:
  mutable std::mutex m_;
  std::shared_ptr<const LiveSnapshot> latest_;
  bool taken_ = true;
  std::uint64_t published_ = 0;
  std::deque<CycleReadout> points_;
};

}  // namespace humanpt
