// humanpt replay: the robot's torch tip T follows a taught path, as a client of the session
// (core/session: Session::follow, the control law in PathFollower). Dry run first through the robot's
// kinematics (IK along the whole path, joint margins, manipulability); then trapezoidal speed profiles
// on the arc length, stopping at corners. Report: tool tip vs path (the robot following its own path:
// no comparison with the paper's Table 3, which scores the vision against a measured truth) and plots.
#include "commands.hpp"
#include "session_print.hpp"

#include <humanpt/calibration/replay_path.hpp>
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/report/report.hpp>
#include <humanpt/session/path_follower.hpp>
#include <humanpt/session/session.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace humanpt::cli {
namespace {
using calibration::kMaxReplaySpeed_mm_s;

/// The `replay` section.
struct ReplayParams {
  Pose fTt = Pose::Identity();   ///< tool_mm: the torch TCP ^F T_T [x, y, z, yaw, pitch, roll]
  double speed_mm_s = 15, accel_mm_s2 = 40;
  double gain_per_s = 5;         ///< K of the feedback on the flange pose error
  double corner_deg = 20;        ///< the torch stops where the path turns more sharply (180: never)
  calibration::ReachLimits reach;
  bool dry_run = true;           ///< check reachability with the robot's kinematics before moving
  std::string out_dir = "results/replay";

  static ReplayParams from_config(const Config& c) {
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
};

struct ReplayOptions {
  std::string config, path_csv, out_dir;
  bool quiet = false;
};

int replay(const ReplayOptions& o) {
  const Config cfg = Config::load(o.config);
  ReplayParams p = ReplayParams::from_config(cfg);
  if (!o.out_dir.empty()) p.out_dir = o.out_dir;
  calibration::PathGeometry path(calibration::read_path_csv(o.path_csv));
  // Stop at the corners: a speed profile alone would turn the velocity within one period there.
  calibration::StopProfile prof(path.length_mm(), path.corners(p.corner_deg), p.speed_mm_s, p.accel_mm_s2);
  const PathFollower follower(path, prof, p.fTt, p.gain_per_s);
  std::printf("replay: %zu samples, %.1f mm, %.1f s at <= %.1f mm/s, <= %.1f mm/s^2, %zu corner stops\n", path.size(),
              path.length_mm(), prof.duration_s(), prof.speed_mm_s(), p.accel_mm_s2, prof.stops());
  std::fflush(stdout);
  SessionOptions so;
  so.out_dir = p.out_dir;
  so.record_name = "replay.csv";
  if (!o.quiet) so.on_progress = print_progress;
  FollowOptions fo;
  fo.dry_run = p.dry_run;
  fo.reach = p.reach;
  fo.metadata = "replay of " + o.path_csv + "; tool_x_mm.. = the tool tip, path_x_mm.. = the path";
  Session session(cfg, SessionParts::robot_only(cfg), so);
  const SessionSummary s = session.follow(follower, fo);
  if (!o.quiet && s.cycles) end_progress_line();
  print_end(s);
  if (s.end == EndReason::Refused) return s.exit_code;
  if (s.score.table)
    std::printf("tool tip vs path, %zu periods (speed clamped in %llu):\n%s", s.score.table->samples,
                static_cast<unsigned long long>(s.speed_clamped_cycles),
                report::format_error_table("replay", *s.score.table, std::nullopt, "path").c_str());
  print_files(s);
  return s.exit_code;
}

}  // namespace

void add_replay_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand("replay", "The robot's tool tip follows a recorded or cleaned path CSV");
  cmd->add_option("--config", opts->config, "YAML config (plugins.robot, robot, replay)")->required();
  cmd->add_option("path", opts->path_csv, "path CSV: t_s or s_mm, then xp_mm..rollp_deg or x_mm..roll_deg")
      ->required();
  cmd->add_option("--out", opts->out_dir, "output folder (default: replay.out or results/replay)");
  cmd->add_flag("--quiet", opts->quiet, "no progress line");
  cmd->callback([opts, &exit_code] { exit_code = replay(*opts); });
}

}  // namespace humanpt::cli
