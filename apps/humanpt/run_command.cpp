// humanpt run: the teach session (core/session) and its printed report: why it ended, the error table
// against the simulator's ground truth next to the paper's, the files written.
#include "commands.hpp"
#include "pose_stream.hpp"
#include "session_print.hpp"

#include <humanpt/config.hpp>
#include <humanpt/report/report.hpp>
#include <humanpt/session/session.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace humanpt::cli {
namespace {

struct RunOptions {
  std::string config, out_dir;
  bool quiet = false;
  bool publish = false;
  std::string publish_endpoint = "tcp://127.0.0.1:5560";
};

int run_experiment(const RunOptions& o) {
  SessionOptions so;
  so.out_dir = o.out_dir;
  if (!o.quiet) so.on_progress = print_progress;
  std::unique_ptr<PoseStream> stream;
  if (o.publish) {
    stream = std::make_unique<PoseStream>(o.publish_endpoint);
    std::printf("publishing each cycle on %s (topic %s, docs/pose_stream.md)\n", o.publish_endpoint.c_str(), kPoseStreamTopic);
    std::fflush(stdout);
    so.on_cycle = [&stream](const CycleView& v) {
      stream->publish(cycle_message(v, true));
      return true;
    };
  }
  const SessionSummary s = run_config(o.config, so);
  if (!o.quiet) end_progress_line();
  std::printf("%s: %llu cycles (%.1f s simulated in %.1f s wall, %.0fx real time), %llu state vectors\n",
              s.experiment.c_str(), static_cast<unsigned long long>(s.cycles), s.simulated_s, s.wall_s,
              s.wall_s > 0 ? s.simulated_s / s.wall_s : 0.0, static_cast<unsigned long long>(s.samples));
  print_end(s);
  if (s.joint_limit_cycles)
    std::printf("warning: a joint was within its margin of a limit for %llu cycles (the arm slowed that joint)\n",
                static_cast<unsigned long long>(s.joint_limit_cycles));
  if (s.singular_cycles)
    std::printf("note: near a singularity for %llu cycles: the arm's manipulability was below its threshold, so its "
                "damped least squares damped the joint rates there (motion slower than commanded)\n",
                static_cast<unsigned long long>(s.singular_cycles));
  // The servo error is not a measurement error; say what it is, once, with its size.
  std::vector<double> servo_mm;
  for (double e : s.error_mm_per_cycle)
    if (std::isfinite(e)) servo_mm.push_back(e);
  if (!servo_mm.empty()) {
    std::sort(servo_mm.begin(), servo_mm.end());
    std::printf("servo error |D - G| (how far the TOB is from the point D the camera servoes to): median %.2f mm, max "
                "%.2f mm; while the hand moves it is the arm's lag behind it (speed / gain), not a measurement error\n",
                servo_mm[servo_mm.size() / 2], servo_mm.back());
  }
  std::printf("TOB lost %llu cycles (%llu times), position-only %llu cycles; max commanded %.1f mm/s %.1f deg/s, "
              "max flange %.1f mm/s %.1f deg/s, limit violations %llu\n",
              static_cast<unsigned long long>(s.tracking.lost_cycles),
              static_cast<unsigned long long>(s.tracking.lost_events),
              static_cast<unsigned long long>(s.tracking.partial_cycles), s.max_cmd_linear_mm_s, s.max_cmd_angular_deg_s,
              s.max_flange_linear_mm_s, s.max_flange_angular_deg_s, static_cast<unsigned long long>(s.limit_violations));
  if (s.score.table) {
    const std::string name = s.experiment == "none" ? "" : s.experiment;
    std::printf("Errors against the simulator's ground truth:\n%s",
                report::format_error_table(name, *s.score.table, s.score.deviation).c_str());
    if (s.score.about_mean) {
      std::printf("The same about the sample mean (the paper's Table 1 convention, a measure of precision):\n%s",
                  report::format_error_table(name, *s.score.about_mean, std::nullopt, "their mean").c_str());
      // Where the static tilts cannot beat Table 1, the user should learn why here, not guess.
      std::printf("(the lowest MAE any estimator could reach from these images, the Cramer-Rao bound, and this run's "
                  "distance from it: scripts/noise_sweep.sh, docs/experiments.md)\n");
    }
  } else {
    std::printf("no state vector with both a measurement and a ground truth: no error table\n");
  }
  const double n = s.cycles ? double(s.cycles) : 1.0;
  std::printf("per cycle: image %.0f us, detect %.0f us, pose %.0f us, servo %.0f us, robot %.0f us, recording %.0f us\n",
              1e6 * s.time_image_s / n, 1e6 * s.time_detect_s / n, 1e6 * s.time_pose_s / n, 1e6 * s.time_servo_s / n,
              1e6 * s.time_robot_s / n, 1e6 * s.time_record_s / n);
  print_files(s);
  if (stream && stream->dropped())
    std::printf("pose stream: %llu messages dropped (a subscriber did not keep up)\n",
                static_cast<unsigned long long>(stream->dropped()));
  return s.exit_code;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run the servo loop and record the TOB path (simulator or robot)");
  cmd->add_option("--config", opts->config, "YAML config (plugins, psvs, tob, detector, servo, cell, world, run)")
      ->required();
  cmd->add_option("--out", opts->out_dir, "output folder (default: run.out or results/<experiment>)");
  cmd->add_flag("--quiet", opts->quiet, "no progress line");
  cmd->add_flag("--publish", opts->publish, "publish the TOB pose, the robot and the recording state each cycle (ZeroMQ PUB, JSON; docs/pose_stream.md)");
  cmd->add_option("--publish-endpoint", opts->publish_endpoint, "where --publish binds (loopback by default)");
  cmd->callback([opts, &exit_code] { exit_code = run_experiment(*opts); });
}

}  // namespace humanpt::cli
