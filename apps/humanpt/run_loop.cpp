#include "run_loop.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/report/plot.hpp>
#include <humanpt/report/recorder.hpp>
#include <humanpt/report/report.hpp>
#include <humanpt/servo.hpp>
#include <humanpt/tob_layout.hpp>

#include <Eigen/SVD>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <cstdio>
#include <filesystem>

namespace humanpt::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

/// The `run` section.
struct RunParams {
  std::string experiment = "none";  ///< static | circle | trapezium | none (which paper table to compare)
  int record_every = 10;            ///< the paper's recording delay, cycles per state vector
  int samples = 0;                  ///< stop after this many state vectors (0: when the path ends)
  double max_duration_s = 600;      ///< safety stop
  double settle_s = 1.0;            ///< keep running this long after the operator stops
  StateVector initial_offset{};     ///< initial camera pose relative to the desired one (simulator)
  bool average = true;              ///< record the mean of each window's measurements (else the last)
  std::string out_dir;
  static RunParams from_config(const Config& c) {
    RunParams p;
    const ConfigNode s = c.section("run");
    if (!s.defined()) return p;
    s.check_keys({"experiment", "record_every", "samples", "max_duration_s", "settle_s", "initial_offset", "out",
                  "average"});
    p.average = s.get<bool>("average", p.average);
    p.experiment = s.get<std::string>("experiment", p.experiment);
    if (p.experiment != "static" && p.experiment != "circle" && p.experiment != "trapezium" && p.experiment != "none")
      s.child("experiment").fail("expected static, circle, trapezium or none, got \"" + p.experiment + "\"");
    p.record_every = s.get<int>("record_every", p.record_every);
    if (p.record_every < 1) s.child("record_every").fail("expected >= 1 cycle");
    p.samples = s.get<int>("samples", p.samples);
    if (p.samples < 0) s.child("samples").fail("expected >= 0");
    p.max_duration_s = s.get<double>("max_duration_s", p.max_duration_s);
    if (!(p.max_duration_s > 0)) s.child("max_duration_s").fail("expected > 0 s");
    p.settle_s = s.get<double>("settle_s", p.settle_s);
    p.initial_offset = s.get<StateVector>("initial_offset", p.initial_offset);
    if (s.has("out")) p.out_dir = c.resolve_path(s.require<std::string>("out"));
    return p;
  }
};

/// The `cell` section: how the camera sits on the flange.
struct CellParams {
  Pose fTc = Pose::Identity();
  static CellParams from_config(const Config& c) {
    CellParams p;
    const ConfigNode s = c.section("cell");
    if (!s.defined()) return p;
    s.check_keys({"fTc"});
    if (s.has("fTc")) p.fTc = from_state(s.require<StateVector>("fTc"));  // ^F T_C
    return p;
  }
};

// Mean of rigid poses: translations averaged, rotations by the chordal mean (the SVD projection of
// the summed matrices), which for the small spreads here equals the geodesic mean to 1e-9 deg.
struct PoseMean {
  Vec3 t = Vec3::Zero();
  Mat3 r = Mat3::Zero();
  int n = 0;
  void add(const Pose& p) { t += p.translation(), r += p.linear(), ++n; }
  Pose mean() const {
    Pose m = Pose::Identity();
    m.translation() = t / n;
    const Eigen::JacobiSVD<Mat3> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 d = Mat3::Identity();
    d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1 : -1;
    m.linear() = svd.matrixU() * d * svd.matrixV().transpose();
    return m;
  }
};

// The cycles between two recorded state vectors.
struct RecordingWindow {
  PoseMean measured, truth_g, truth_p;
  double sum_t = 0, last_t_s = 0;
  int n = 0, truth_n = 0;
  void add_measured(const Pose& wTg, double t, const SceneTruth& truth) {
    measured.add(wTg);
    sum_t += t, ++n;
    if (truth.valid) truth_g.add(truth.wTg), truth_p.add(truth.wTp), ++truth_n;
  }
  double mean_t() const { return sum_t / n; }
  Pose mean_measured() const { return measured.mean(); }
  Pose mean_truth_g() const { return truth_g.mean(); }
  Pose mean_truth_p() const { return truth_p.mean(); }
  void clear() { *this = RecordingWindow{}; }
};

// G from the visible sources of a partial view, using the last full pose's orientation and the labels;
// without labels, the mean of what is visible.
Vec3 partial_target(const Detection& d, const std::array<Vec3, 3>& model_g, const Pose* last_cTg) {
  Vec3 sum = Vec3::Zero();
  int labelled = 0;
  for (const auto& p : d.pairs)
    if (last_cTg && p.label != SourceLabel::Unknown) {
      sum += p.point_mm - last_cTg->linear() * model_g[static_cast<std::size_t>(p.label)];
      ++labelled;
    }
  if (labelled) return sum / labelled;
  sum.setZero();
  for (const auto& p : d.pairs) sum += p.point_mm;
  return sum / static_cast<double>(d.pairs.size());
}

}  // namespace

RunSummary run_loop(const RunOptions& o) {
  const Config config = Config::load(o.config);
  const PluginSet plugins(config);
  const RunParams run = RunParams::from_config(config);
  const CellParams cell = CellParams::from_config(config);
  const ServoParams servo_params = ServoParams::from_config(config);
  const TobLayout layout = TobLayout::from_config(config.section("tob"));
  const auto model_g = layout.sources_in_g();

  auto robot = plugins.robot();
  auto source = plugins.image_source();
  auto detector = plugins.feature_detector();
  auto estimator = plugins.pose_estimator();
  PoseServo servo(servo_params, cell.fTc);
  SimulatedScene* scene = source->simulated_scene();

  RunSummary sum;
  sum.experiment = run.experiment;
  const std::string out_dir = !o.out_dir.empty() ? o.out_dir : !run.out_dir.empty() ? run.out_dir : "results/" + run.experiment;
  std::filesystem::create_directories(out_dir);
  const bool with_tip = layout.tip_mm.has_value();
  Pose gTp = Pose::Identity();
  if (with_tip) gTp.translation() = *layout.tip_mm;

  if (robot->start() == RobotStatus::Fault) throw InputError("robot: cannot start: " + robot->last_error());
  RobotState state;
  robot->read(state);
  // Simulator: put the arm where an operator would, looking at the TOB, off by the configured offset.
  if (scene && robot->simulated_robot()) {
    const Pose wTc_goal = scene->initial_tob() * servo.cTd().inverse();
    const Pose wTf0 = wTc_goal * from_state(run.initial_offset) * cell.fTc.inverse();
    if (!robot->simulated_robot()->place_flange(wTf0))
      throw InputError("robot: the initial pose (TOB at dz with run.initial_offset) is out of reach of the arm");
    robot->read(state);
  }
  const Pose wTf_initial = state.wTf;
  sum.csv_path = out_dir + "/states.csv";
  report::StateRecorder recorder(sum.csv_path, with_tip, report::recording_metadata(run.experiment, o.config));

  g_interrupted = false;
  auto old_handler = std::signal(SIGINT, on_sigint);
  const double period = robot->period_s();
  const double max_rad_s = deg2rad(servo_params.max_angular_deg_s);
  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  bool was_lost = false;
  std::optional<Pose> last_cTg;
  double t = 0, end_t = -1;
  Pose prev_wTf = state.wTf;
  Frame frame;
  std::vector<report::RecordRow> rows;
  RecordingWindow window;
  for (std::uint64_t cycle = 0;; ++cycle) {
    if (g_interrupted) { sum.interrupted = true; break; }
    if (t > run.max_duration_s) break;
    if (run.samples > 0 && sum.samples >= static_cast<std::uint64_t>(run.samples)) break;
    if (scene && scene->finished() && end_t < 0) end_t = t + run.settle_s;
    if (end_t >= 0 && t >= end_t) break;

    auto tick = std::chrono::steady_clock::now();
    auto lap = [&tick](double& acc) {
      const auto now = std::chrono::steady_clock::now();
      acc += std::chrono::duration<double>(now - tick).count();
      tick = now;
    };
    if (robot->read(state) == RobotStatus::Fault) throw InputError("robot: " + robot->last_error());
    if (cycle > 0) {  // measured flange speed over the last period
      const Pose d = prev_wTf.inverse() * state.wTf;
      const double v = d.translation().norm() / period, w = rad2deg(Eigen::AngleAxisd(d.linear()).angle()) / period;
      sum.max_flange_linear_mm_s = std::max(sum.max_flange_linear_mm_s, v);
      sum.max_flange_angular_deg_s = std::max(sum.max_flange_angular_deg_s, w);
    }
    prev_wTf = state.wTf;
    const Pose wTc = state.wTf * cell.fTc;
    if (scene) scene->set_camera(wTc, t);
    lap(sum.time_robot_s);
    const GrabStatus gs = source->grab(frame);
    lap(sum.time_image_s);
    if (gs == GrabStatus::EndOfStream) break;
    Detection det;
    PoseResult pose;
    if (gs == GrabStatus::Ok) {
      det = detector->detect(frame.image);
      lap(sum.time_detect_s);
      pose = estimator->estimate(det);
      lap(sum.time_pose_s);
    }
    FlangeTwist cmd;
    std::string flags;
    if (pose.ok) {
      cmd = servo.track(pose.cTg);
      last_cTg = pose.cTg;
      was_lost = false;
      flags = "ok";
    } else if (!det.pairs.empty()) {
      cmd = servo.track_position(partial_target(det, model_g, last_cTg ? &*last_cTg : nullptr));
      ++sum.partial_cycles;
      flags = "partial";
    } else {
      if (!was_lost) ++sum.lost_events;
      was_lost = true;
      ++sum.lost_cycles;
      flags = "lost";
      if (servo_params.on_loss == LossBehaviour::ReturnToInitialLocation) {
        cmd = servo.move_to(state.wTf, wTf_initial);
        ++sum.returning_cycles;
        flags += "|returning";
      }
    }
    lap(sum.time_servo_s);
    sum.error_mm_per_cycle.push_back(pose.ok ? servo.last_error_mm() : NAN);
    const double v = cmd.v_mm_s.norm(), w = rad2deg(cmd.w_rad_s.norm());
    sum.max_cmd_linear_mm_s = std::max(sum.max_cmd_linear_mm_s, v);
    sum.max_cmd_angular_deg_s = std::max(sum.max_cmd_angular_deg_s, w);
    if (v > servo_params.max_linear_mm_s * (1 + 1e-9) || cmd.w_rad_s.norm() > max_rad_s * (1 + 1e-9))
      ++sum.limit_violations;
    if (state.flags & kNearJointLimit) flags += "|joint_limit", ++sum.joint_limit_cycles;
    if (state.flags & kNearSingularity) flags += "|singular", ++sum.singular_cycles;

    // Recording: one state vector every record_every cycles. With run.average (default) it is the mean
    // of the window's measurements, stamped at their mean time and scored against the mean of the truth
    // over the same cycles; otherwise the last cycle's measurement.
    if (!run.average) window.clear();
    if (pose.ok) window.add_measured(wTc * pose.cTg, t, scene ? scene->truth() : SceneTruth{});
    window.last_t_s = t;
    if ((cycle + 1) % static_cast<std::uint64_t>(run.record_every) == 0) {
      report::RecordRow row;
      row.t_s = window.n ? window.mean_t() : t;
      row.cycle = cycle;
      row.n_sources = static_cast<int>(det.pairs.size());
      row.flags = flags;
      if (window.n) {
        const Pose wTg = window.mean_measured();
        row.X_WG = to_state(wTg);
        if (with_tip) row.X_WP = to_state(wTg * gTp);
        if (window.truth_n) {
          row.true_X_WG = to_state(window.mean_truth_g());
          if (with_tip) row.true_X_WP = to_state(window.mean_truth_p());
        }
      } else if (scene && scene->truth().valid) {
        row.true_X_WG = to_state(scene->truth().wTg);
        if (with_tip) row.true_X_WP = to_state(scene->truth().wTp);
      }
      recorder.append(row);
      rows.push_back(row);
      ++sum.samples;
      window.clear();
    }
    lap(sum.time_record_s);
    if (o.on_cycle &&
        !o.on_cycle(CycleView{t, cycle, state.wTf, wTc, det, pose, scene ? scene->truth() : SceneTruth{}})) {
      sum.cycles = cycle + 1;
      break;
    }
    robot->command(cmd);
    lap(sum.time_robot_s);
    t += period;
    sum.cycles = cycle + 1;
    if (!o.quiet && cycle % 100 == 0) {
      std::fprintf(stderr, "\r  t = %6.1f s  cycle %6llu  samples %5llu  servo error %7.3f mm %6.3f deg  lost %llu   ",
                   t, static_cast<unsigned long long>(cycle), static_cast<unsigned long long>(sum.samples),
                   servo.last_error_mm(), servo.last_error_deg(), static_cast<unsigned long long>(sum.lost_cycles));
      std::fflush(stderr);
    }
  }
  robot->stop();
  std::signal(SIGINT, old_handler);
  recorder.close();
  if (!o.quiet) std::fprintf(stderr, "\n");
  sum.simulated_s = t;
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  sum.cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  sum.final_error_mm = servo.last_error_mm();
  sum.final_error_deg = servo.last_error_deg();

  // Score the recorded vectors against the truth at the same instants (tip when there is one).
  std::vector<report::RecordRow> scored;
  for (const auto& r : rows)
    if ((with_tip ? r.X_WP && r.true_X_WP : r.X_WG && r.true_X_WG)) scored.push_back(r);
  std::optional<report::DistanceSummary> deviation;
  if (!scored.empty()) {
    sum.table = report::compute_errors(scored, with_tip);
    sum.has_table = true;
    if (run.experiment == "static") {
      // The paper's Table 1 has ME ~ 1e-13: its "true state" is the mean of its own samples. The same
      // statistics about our sample mean show the precision on the paper's terms.
      std::vector<StateVector> measured;
      for (const auto& r : scored) measured.push_back(with_tip ? *r.X_WP : *r.X_WG);
      std::array<double, 6> acc{};
      for (const auto& m : measured)
        for (std::size_t k = 0; k < 6; ++k) acc[k] += m.as_array()[k] / static_cast<double>(measured.size());
      const StateVector mean{acc[0], acc[1], acc[2], acc[3], acc[4], acc[5]};
      sum.table_about_mean = report::compute_errors(measured, std::vector<StateVector>(measured.size(), mean));
    }
    if (scene && run.experiment != "static" && scene->ideal_path().size() > 1) {
      std::vector<double> d;
      const auto ideal = scene->ideal_path();
      const bool closed = (ideal.front() - ideal.back()).norm() < 1e-6;
      for (const auto& r : scored) {
        const StateVector& x = with_tip ? *r.X_WP : *r.X_WG;
        d.push_back(report::distance_to_polyline(Vec3(x.x_mm, x.y_mm, x.z_mm), ideal, closed));
      }
      deviation = report::summarize_distances(d);
    }
  }
  sum.metrics_path = out_dir + "/metrics.json";
  report::MetricsExtra extra{{"cycles", double(sum.cycles)},
                             {"samples", double(sum.samples)},
                             {"lost_cycles", double(sum.lost_cycles)},
                             {"lost_events", double(sum.lost_events)},
                             {"partial_cycles", double(sum.partial_cycles)},
                             {"max_cmd_linear_mm_s", sum.max_cmd_linear_mm_s},
                             {"max_cmd_angular_deg_s", sum.max_cmd_angular_deg_s},
                             {"max_flange_linear_mm_s", sum.max_flange_linear_mm_s},
                             {"max_flange_angular_deg_s", sum.max_flange_angular_deg_s},
                             {"limit_violations", double(sum.limit_violations)},
                             {"joint_limit_cycles", double(sum.joint_limit_cycles)},
                             {"singular_cycles", double(sum.singular_cycles)},
                             {"simulated_s", sum.simulated_s},
                             {"wall_s", sum.wall_s},
                             {"cpu_s", sum.cpu_s}};
  if (sum.has_table)
    report::write_metrics_json(sum.metrics_path, run.experiment, sum.table, deviation, extra);
  if (!rows.empty()) sum.plots = report::write_paper_figures(rows, out_dir, run.experiment);
  sum.path_deviation = deviation;
  return sum;
}

}  // namespace humanpt::cli

namespace humanpt::cli {

int run_experiment(const RunOptions& o) {
  const RunSummary s = run_loop(o);
  std::printf("%s: %llu cycles (%.1f s simulated in %.1f s wall, %.0fx real time), %llu state vectors%s\n",
              s.experiment.c_str(), static_cast<unsigned long long>(s.cycles), s.simulated_s, s.wall_s,
              s.wall_s > 0 ? s.simulated_s / s.wall_s : 0.0, static_cast<unsigned long long>(s.samples),
              s.interrupted ? " (interrupted)" : "");
  if (s.joint_limit_cycles || s.singular_cycles)
    std::printf("warning: a joint near its limit for %llu cycles, near a singularity for %llu cycles\n",
                static_cast<unsigned long long>(s.joint_limit_cycles), static_cast<unsigned long long>(s.singular_cycles));
  std::printf("TOB lost %llu cycles (%llu times), position-only %llu cycles; max commanded %.1f mm/s %.1f deg/s, "
              "max flange %.1f mm/s %.1f deg/s, limit violations %llu\n",
              static_cast<unsigned long long>(s.lost_cycles), static_cast<unsigned long long>(s.lost_events),
              static_cast<unsigned long long>(s.partial_cycles), s.max_cmd_linear_mm_s, s.max_cmd_angular_deg_s,
              s.max_flange_linear_mm_s, s.max_flange_angular_deg_s, static_cast<unsigned long long>(s.limit_violations));
  if (s.has_table) {
    const std::string name = s.experiment == "none" ? "" : s.experiment;
    std::printf("Errors against the simulator's ground truth:\n%s",
                report::format_error_table(name, s.table, s.path_deviation).c_str());
    if (s.table_about_mean) {
      std::printf("The same about the sample mean (the paper's Table 1 convention, a measure of precision):\n%s",
                  report::format_error_table(name, *s.table_about_mean, std::nullopt, "their mean").c_str());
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
  std::printf("files: %s  %s\n", s.csv_path.c_str(), s.has_table ? s.metrics_path.c_str() : "");
  for (const auto& p : s.plots) std::printf("       %s\n", p.c_str());
  return 0;
}

}  // namespace humanpt::cli
