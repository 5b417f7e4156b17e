#pragma once
// The operator's controls that act on a running teach loop (the operator's window), without Qt.
// Any thread may set them; the loop reads them once per cycle (values(), jog_at()) and applies them
// between two cycles. Every setter validates: a value out of range is refused (false) or clamped
// (speed scale), so nothing the window sends can make the loop exceed the configured maxima.
#include <humanpt/detector_tuning.hpp>
#include <humanpt/geometry.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/servo.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>

namespace humanpt {

/// The frame a jog's twist is expressed in: W (world, axes of the robot base, about the flange origin)
/// or F (tool: the flange's own axes).
enum class JogFrame { World, Tool };

/// Jogging moves at most this fraction of the configured maxima (times the speed scale).
constexpr double kJogSpeedFraction = 0.25;
/// A jog older than this is dropped (dead man): a window that stalls or loses a key-release cannot
/// keep the arm moving. The window re-sends a held jog every 50 ms.
constexpr double kJogDeadman_s = 0.25;

class LiveControls {
 public:
  using Clock = std::chrono::steady_clock;

  /// What the loop applies at the start of a cycle. An unset optional keeps the config's value.
  struct Values {
    bool servo_paused = false;  ///< the servo holds the arm (jogging still works)
    bool recording = true;      ///< state vectors are written to states.csv
    std::optional<double> dz_mm;
    std::optional<int> record_every;
    std::optional<LossBehaviour> on_loss;
    std::optional<bool> position_only;
    double speed_scale = 1;     ///< 0..1 of servo.max_linear_mm_s / servo.max_angular_deg_s
    std::optional<SegmentationSettings> segmentation;
    std::uint64_t segmentation_serial = 0;  ///< bumped by every set_segmentation()
  };

  /// A jog at a given time: active when it is fresh (younger than kJogDeadman_s) and the servo is paused.
  struct Jog {
    bool active = false;
    JogFrame frame = JogFrame::Tool;
    FlangeTwist twist;  ///< in `frame`: mm/s, rad/s (before the jog's limits)
  };

  void set_servo_paused(bool paused);
  void set_recording(bool on);
  /// @return false (nothing changed) unless 0 < dz_mm < 10 m and finite.
  bool set_dz_mm(double dz_mm);
  /// @return false unless 1 <= n <= 10000.
  bool set_record_every(int n);
  void set_on_loss(LossBehaviour b);
  void set_position_only(bool allowed);
  /// Clamped to [0, 1]; NaN counts as 0 (the arm holds still).
  void set_speed_scale(double scale);
  /// @return false unless the threshold is 0..254 (the detector itself may still refuse; the loop
  /// then keeps the old settings and reports why in the readouts).
  bool set_segmentation(const SegmentationSettings& s);

  /// Jog: the twist is held for kJogDeadman_s from `now`. Non-finite components refuse the jog (false)
  /// and stop any jog in progress.
  bool jog(const Vec3& v_mm_s, const Vec3& w_rad_s, JogFrame frame, Clock::time_point now = Clock::now());
  void stop_jog();

  /// The operator's stop: the loop sends no further command and stops the robot (thread-safe, lock-free).
  /// It also notes how many commands the loop had sent then (the flag is set first, so at most one
  /// command, the one whose check came before it, can follow: commands_sent() <= that + 1).
  void request_stop() {
    stop_.store(true);
    std::uint64_t none = kNoStop;
    sent_at_stop_.compare_exchange_strong(none, sent_.load());
  }
  bool stop_requested() const { return stop_.load(); }

  /// Counted by the loop after each robot command; read by whoever wants to judge a stop in the loop's
  /// own cycles rather than in what a window has drawn.
  void note_command_sent() { sent_.fetch_add(1); }
  std::uint64_t commands_sent() const { return sent_.load(); }
  /// commands_sent() at the first request_stop(); empty before one.
  std::optional<std::uint64_t> commands_sent_at_stop() const {
    const std::uint64_t n = sent_at_stop_.load();
    return n == kNoStop ? std::nullopt : std::optional<std::uint64_t>(n);
  }

  Values values() const;
  Jog jog_at(Clock::time_point now) const;

 private:
  mutable std::mutex m_;
  Values v_;
  Jog jog_;
  Clock::time_point jog_stamp_{};
  std::atomic<bool> stop_{false};
  static constexpr std::uint64_t kNoStop = ~std::uint64_t{0};
  std::atomic<std::uint64_t> sent_{0}, sent_at_stop_{kNoStop};
};

/// The flange twist the loop sends this cycle (frame F), from the servo's command, the controls and the
/// flange pose ^W T_F: the servo's command scaled to speed_scale times the maxima when it runs, zero when
/// paused, or the jog (paused only) turned into F and limited to kJogSpeedFraction of that. Never above
/// max_linear_mm_s / max_angular_rad_s; a non-finite input gives zero.
FlangeTwist live_command(const FlangeTwist& servo_cmd, const LiveControls::Values& values, const LiveControls::Jog& jog,
                         const Pose& wTf, double max_linear_mm_s, double max_angular_rad_s);

}  // namespace humanpt
