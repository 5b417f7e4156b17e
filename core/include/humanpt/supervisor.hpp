#pragma once
// What the servo does each cycle with what the vision delivered: the supervisor of the teach loop.
// It owns the decisions the paper leaves to the operator's options (section 5):
//   full pose       -> 6-DOF tracking of ^C T_G (PoseServo::track);
//   1-2 sources     -> position-only tracking of G, placed from the visible sources with the last full
//                      pose's orientation and the sources' labels (without labels: their mean);
//   nothing         -> "stop on the current location" (zero twist) or "return to the initial location"
//                      (PoseServo::move_to), by servo.on_loss.
// It holds no robot and no plugin: a value-in, twist-out state machine, unit-tested without the loop.
#include <humanpt/features.hpp>
#include <humanpt/interfaces.hpp>
#include <humanpt/servo.hpp>

#include <array>
#include <cstdint>
#include <optional>

namespace humanpt {

/// What the supervisor made of one cycle.
enum class Tracking { Full, Partial, Lost, Returning };
/// "ok", "partial", "lost", "lost|returning": the flags column of a recording.
const char* to_string(Tracking t);

struct SupervisorCounts {
  std::uint64_t full_cycles = 0, partial_cycles = 0, lost_cycles = 0, returning_cycles = 0;
  std::uint64_t lost_events = 0;  ///< times the TOB went from seen to lost
};

class TrackingSupervisor {
 public:
  /// @param servo the task it commands (owned by the caller, outlives this)
  /// @param model_g the sources A, B, C in the TOB frame G (TobLayout::sources_in_g)
  TrackingSupervisor(PoseServo& servo, const std::array<Vec3, 3>& model_g);

  /// The preset initial location of "return" (^W T_F). Until it is set, a loss stops on the spot.
  void set_initial_location(const Pose& wTf) { wTf_initial_ = wTf; }
  /// Loss behaviour at run time (the operator may change it while the loop runs).
  void set_loss_behaviour(LossBehaviour b) { on_loss_ = b; }
  LossBehaviour loss_behaviour() const { return on_loss_; }
  /// With false, 1-2 visible sources count as lost (no position-only tracking).
  void set_position_only(bool allowed) { position_only_ = allowed; }

  /// One cycle. `pose` must be finite when ok (the session checks). `wTf` is the flange now.
  /// @return the flange twist to command (frame F, saturated by the servo).
  FlangeTwist step(const Detection& detection, const PoseResult& pose, const Pose& wTf);
  /// Forget the last pose (a new run, or the operator moved the TOB away on purpose).
  void reset();

  Tracking last() const { return last_; }
  const SupervisorCounts& counts() const { return counts_; }
  /// The target G of the last partial view, in C (for display and tests).
  const std::optional<Vec3>& partial_target_c() const { return partial_target_c_; }

 private:
  Vec3 partial_target(const Detection& d) const;

  PoseServo& servo_;
  std::array<Vec3, 3> model_g_;
  LossBehaviour on_loss_;
  bool position_only_ = true;
  std::optional<Pose> last_cTg_, wTf_initial_;
  std::optional<Vec3> partial_target_c_;
  bool was_lost_ = false;
  Tracking last_ = Tracking::Lost;
  SupervisorCounts counts_;
};

}  // namespace humanpt
