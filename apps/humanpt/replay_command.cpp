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
#include <humanpt/session/replay_params.hpp>
#include <humanpt/session/session.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

namespace humanpt::cli {
namespace {

struct ReplayOptions {
  std::string config, path_csv, out_dir;
  bool quiet = false;
};

int replay(const ReplayOptions& o) {
  const Config cfg = Config::load(o.config);
  ReplayParams p = ReplayParams::from_config(cfg);
  if (!o.out_dir.empty()) p.out_dir = o.out_dir;
  const PathFollower follower = make_follower(p, o.path_csv);
  const calibration::PathGeometry& path = follower.path();
  const calibration::StopProfile& prof = follower.profile();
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
