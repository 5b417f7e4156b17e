#pragma once
// The teach loop's side of the operator's window (private to core/session): it applies the live
// controls between two cycles, shapes the command, measures the wall period and fills the snapshot.
#include <humanpt/session/live_controls.hpp>
#include <humanpt/session/live_view.hpp>

#include <array>
#include <chrono>
#include <memory>

namespace humanpt {

class LiveLink {
 public:
  using Clock = std::chrono::steady_clock;
  LiveLink(std::shared_ptr<LiveControls> controls, std::shared_ptr<SnapshotSlot> view, PoseServo& servo,
           TrackingSupervisor& supervisor, int record_every, bool position_only, const SegmentationSettings* seg);

  /// Start of a cycle: the wall period, then the controls (dz, loss behaviour, position-only; the
  /// segmentation is returned in `seg_due` when it changed, for the loop to hand to the detector).
  void begin_cycle(Clock::time_point now, std::optional<SegmentationSettings>& seg_due);
  /// What the detector said to the last segmentation change ("" applied).
  void segmentation_result(const SegmentationSettings& s, const std::string& error);
  int record_every() const { return record_every_; }
  bool recording() const { return values_.recording; }
  /// The command to send, from the servo's (never above the maxima).
  FlangeTwist command(const FlangeTwist& servo_cmd, const Pose& wTf, double max_linear_mm_s, double max_angular_rad_s);
  bool has_view() const { return view_ != nullptr; }
  /// The view wants a new snapshot (it took the last one).
  bool snapshot_wanted() const { return view_ && view_->wanted(); }
  /// Fills the readout's own fields (period, jitter, controls, limits); the loop fills the rest.
  void fill(CycleReadout& r) const;
  void publish_point(const CycleReadout& r) { if (view_) view_->add_point(r); }
  void publish(std::shared_ptr<const LiveSnapshot> s) { if (view_) view_->publish(std::move(s)); }
  const std::string& tuning_error() const { return tuning_error_; }

 private:
  std::shared_ptr<LiveControls> controls_;
  std::shared_ptr<SnapshotSlot> view_;
  PoseServo& servo_;
  TrackingSupervisor& supervisor_;
  LiveControls::Values values_;
  bool jogging_ = false;
  int record_every_;
  bool position_only_;
  bool has_tuning_ = false;
  SegmentationSettings seg_;
  std::uint64_t seg_serial_ = 0;
  std::string tuning_error_;
  double limit_linear_mm_s_ = 0, limit_angular_deg_s_ = 0;
  std::optional<Clock::time_point> last_start_;
  double wall_period_s_ = 0;
  std::array<double, 100> periods_{};
  std::size_t n_periods_ = 0;
};

}  // namespace humanpt
