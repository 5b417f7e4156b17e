#include <humanpt/session/replay_params.hpp>

#include <humanpt/calibration/path_file.hpp>
#include <humanpt/config.hpp>

namespace humanpt {

using calibration::kMaxReplaySpeed_mm_s;

ReplayParams ReplayParams::from_config(const Config& c) {
  ReplayParams p;
  const ConfigNode s = c.section("replay");
  if (s.defined()) {
    s.check_keys({"tool_mm", "speed_mm_s", "accel_mm_s2", "gain_per_s", "joint_margin_deg",
                  "min_manipulability", "corner_deg", "dry_run", "out"});
    p.fTt = from_state(s.get<StateVector>("tool_mm", StateVector{}));
    p.speed_mm_s = s.get<double>("speed_mm_s", p.speed_mm_s);
    if (!(p.speed_mm_s > 0 && p.speed_mm_s <= kMaxReplaySpeed_mm_s)) s.child("speed_mm_s").fail("expected in (0, 100] mm/s");
    p.accel_mm_s2 = s.get<double>("accel_mm_s2", p.accel_mm_s2);
    if (!(p.accel_mm_s2 > 0)) s.child("accel_mm_s2").fail("expected > 0 mm/s^2");
    p.gain_per_s = s.get<double>("gain_per_s", p.gain_per_s);
    if (!(p.gain_per_s >= 0)) s.child("gain_per_s").fail("expected >= 0 1/s");
    p.corner_deg = s.get<double>("corner_deg", p.corner_deg);
    if (!(p.corner_deg > 0 && p.corner_deg <= 180)) s.child("corner_deg").fail("expected in (0, 180] deg");
    p.reach.joint_margin_deg = s.get<double>("joint_margin_deg", p.reach.joint_margin_deg);
    p.reach.min_manipulability = s.get<double>("min_manipulability", p.reach.min_manipulability);
    p.dry_run = s.get<bool>("dry_run", p.dry_run);
    if (s.has("out")) p.out_dir = c.resolve_path(s.require<std::string>("out"));
  }
  return p;
  }

PathFollower make_follower(const ReplayParams& p, const std::string& path_csv) {
  calibration::PathGeometry path(calibration::read_path_csv(path_csv));
  // Stop at the corners: a speed profile alone would turn the velocity within one period there.
  calibration::StopProfile prof(path.length_mm(), path.corners(p.corner_deg), p.speed_mm_s, p.accel_mm_s2);
  return PathFollower(path, prof, p.fTt, p.gain_per_s);
}

}  // namespace humanpt
