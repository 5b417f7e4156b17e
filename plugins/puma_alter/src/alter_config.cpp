// AlterParams::from_config and the twist -> per-cycle correction conversion.
#include "alter_robot.hpp"

#include <humanpt/config.hpp>

#include <dlfcn.h>
#include <filesystem>

namespace humanpt::alter {
namespace {

// Where this plugin module lives, so that the emulator is found in the build's bin/ next to it.
std::string default_emulator_path() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&default_emulator_path), &info) && info.dli_fname) {
    const std::filesystem::path so(info.dli_fname);
    return (so.parent_path() / ".." / "bin" / "alter_emulator").lexically_normal().string();
  }
  return "alter_emulator";
}

}  // namespace

AlterParams AlterParams::from_config(const Config& config) {
  AlterParams p;
  const ConfigNode robot = config.section("robot");
  if (!robot.defined()) return p;
  p.period_s = robot.get<double>("period_s", p.period_s);
  if (!(p.period_s > 0 && p.period_s < 1)) robot.child("period_s").fail("expected a cycle in (0, 1) s");
  p.config_file = config.file();
  p.wTb = from_state(robot.get<StateVector>("base", StateVector{}));
  const ConfigNode s = robot.child("alter");
  if (!s.defined()) return p;
  s.check_keys({"device", "baud", "frame", "cumulative", "max_linear_mm_s", "max_angular_deg_s", "report_timeout_ms",
                "dead_link_cycles", "connect_timeout_ms", "emulator", "emulator_path", "emulator_args"});
  p.device = s.get<std::string>("device", p.device);
  p.baud = s.get<int>("baud", p.baud);
  if (!baud_constant(p.baud)) s.child("baud").fail("expected 9600, 19200, 38400, 57600, 115200 or 230400");
  const std::string frame = s.get<std::string>("frame", "tool");
  if (frame != "tool" && frame != "world") s.child("frame").fail("expected tool or world, got \"" + frame + "\"");
  p.world_frame = frame == "world";
  p.cumulative = s.get<bool>("cumulative", p.cumulative);
  p.max_linear_mm_s = s.get<double>("max_linear_mm_s", p.max_linear_mm_s);
  if (!(p.max_linear_mm_s > 0 && p.max_linear_mm_s <= 100)) s.child("max_linear_mm_s").fail("expected (0, 100] mm/s");
  p.max_angular_deg_s = s.get<double>("max_angular_deg_s", p.max_angular_deg_s);
  if (!(p.max_angular_deg_s > 0 && p.max_angular_deg_s <= 60)) s.child("max_angular_deg_s").fail("expected (0, 60] deg/s");
  p.report_timeout_ms = s.get<int>("report_timeout_ms", p.report_timeout_ms);
  if (p.report_timeout_ms < 1) s.child("report_timeout_ms").fail("expected >= 1 ms");
  p.dead_link_cycles = s.get<int>("dead_link_cycles", p.dead_link_cycles);
  if (p.dead_link_cycles < 1) s.child("dead_link_cycles").fail("expected >= 1 cycle");
  p.connect_timeout_ms = s.get<int>("connect_timeout_ms", p.connect_timeout_ms);
  if (p.connect_timeout_ms < 1) s.child("connect_timeout_ms").fail("expected >= 1 ms");
  p.emulator = s.get<bool>("emulator", p.emulator);
  p.emulator_path = s.has("emulator_path") ? config.resolve_path(s.require<std::string>("emulator_path"))
                                           : default_emulator_path();
  p.emulator_args = s.get<std::vector<std::string>>("emulator_args", {});
  if (p.emulator && p.config_file.empty()) s.fail("the emulator needs the config as a file (got an in-memory config)");
  return p;
}

Correction twist_to_correction(const FlangeTwist& fV, const Mat3& wRf, const AlterParams& p, bool& clamped) {
  Vec3 d_mm = fV.v_mm_s * p.period_s, r_rad = fV.w_rad_s * p.period_s;
  if (!d_mm.allFinite() || !r_rad.allFinite()) d_mm.setZero(), r_rad.setZero();
  // One quantum (1e-3 mm, 2e-5 deg) under the limit, so that rounding on the wire never exceeds it.
  const double max_mm = p.max_linear_mm_s * p.period_s - 1e-3;
  const double max_rad = deg2rad(p.max_angular_deg_s * p.period_s - 2e-5);
  clamped = false;
  // Scale the whole screw, not each part, so the direction of motion is kept.
  double scale = 1;
  if (d_mm.norm() > max_mm) scale = std::min(scale, max_mm / d_mm.norm());
  if (r_rad.norm() > max_rad) scale = std::min(scale, max_rad / r_rad.norm());
  if (scale < 1) d_mm *= scale, r_rad *= scale, clamped = true;
  if (p.world_frame) d_mm = wRf * d_mm, r_rad = wRf * r_rad;
  Correction c;
  for (int k = 0; k < 3; ++k) c.d_mm[k] = d_mm[k], c.r_deg[k] = rad2deg(r_rad[k]);
  c.mode = static_cast<std::uint8_t>((p.world_frame ? kModeWorld : 0) | (p.cumulative ? kModeCumulative : 0));
  return c;
}

}  // namespace humanpt::alter
