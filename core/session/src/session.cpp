// The session's loops. Both share one skeleton (cycle_prologue, the guarded plugin calls, the robot's
// status handling, the recording) and differ only in where the command comes from: the supervisor
// (teach) or the path follower (replay).
#include <humanpt/session/session.hpp>

#include "session_live.hpp"
#include "session_loop.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/robot_link.hpp>
#include <humanpt/session/path_follower.hpp>

#include <filesystem>
#include <thread>

namespace humanpt {

Session::Session(const Config& config, SessionParts parts, SessionOptions options)
    : config_file_(config.file()),
      parts_(std::move(parts)),
      options_(std::move(options)),
      run_(RunParams::from_config(config)),
      cell_(CellParams::from_config(config)),
      servo_params_(ServoParams::from_config(config)),
      layout_(TobLayout::from_config(config.section("tob"))) {
  if (!parts_.robot) throw std::invalid_argument("Session: no robot");
  servo_ = std::make_unique<PoseServo>(servo_params_, cell_.fTc);
  supervisor_ = std::make_unique<TrackingSupervisor>(*servo_, layout_.sources_in_g());
  out_dir_ = !options_.out_dir.empty() ? options_.out_dir
             : !run_.out_dir.empty()   ? run_.out_dir
                                       : "results/" + run_.experiment;
}

Session::~Session() = default;

bool Session::stop_now() const {
  return stop_requested_ || (options_.live && options_.live->stop_requested());
}

SessionSummary Session::run() {
  if (!parts_.source || !parts_.detector || !parts_.estimator)
    throw std::logic_error("Session::run needs an image source, a detector and a pose estimator");
  const bool with_tip = layout_.tip_mm.has_value();
  std::optional<Pose> gTp;
  if (with_tip) gTp = Pose(Eigen::Translation3d(*layout_.tip_mm));
  SimulatedScene* scene = parts_.source->simulated_scene();

  Loop L(*this, Loop::Mode::Teach);
  L.sum.experiment = run_.experiment;
  L.with_tip = with_tip;
  L.open_record(out_dir_, options_.record_name, with_tip,
                report::recording_metadata(run_.experiment, config_file_));
  if (scene) L.ideal_path = scene->ideal_path();

  std::optional<SignalScope> signals;
  if (options_.handle_signals) signals.emplace();
  RobotState state;
  if (L.start(state)) {
    // Simulator: put the arm where an operator would, looking at the TOB, off by the configured offset.
    if (scene && parts_.robot->simulated_robot()) {
      const Pose wTc_goal = scene->initial_tob() * servo_->cTd().inverse();
      const Pose wTf0 = wTc_goal * from_state(run_.initial_offset) * cell_.fTc.inverse();
      bool placed = false;
      if (L.call(parts_.robot_name + " place_flange()", L.sum.time_robot_s,
                 [&] { placed = parts_.robot->simulated_robot()->place_flange(wTf0); }) &&
          !placed)
        L.end(EndReason::StartFailed, "the initial pose (TOB at dz with run.initial_offset) is out of reach of the arm");
      L.prev_wTf.reset();  // a placement is no motion: the speeds are measured from here
      if (!L.ended) L.read(state);
    }
  }
  if (!L.ended) supervisor_->set_initial_location(state.wTf);

  report::RecordingWindow window(run_.average, gTp);
  // The operator's window, when there is one: its controls are applied between cycles.
  DetectorTuning* tuning = nullptr;
  std::optional<SegmentationSettings> seg0;
  if (!L.ended && (options_.live || options_.view) &&
      L.call(parts_.detector_name + " tuning()", L.sum.time_detect_s, [&] {
        tuning = parts_.detector->tuning();
        if (tuning) seg0 = tuning->segmentation();
      }) == false)
    tuning = nullptr;
  // The robot's link (ALTER's line, the server's socket), copied into each snapshot the window takes.
  const RobotLink* link = L.window_link();
  LiveLink live(options_.live, options_.view, *servo_, *supervisor_, run_.record_every, true, seg0 ? &*seg0 : nullptr);
  // The window's copy of this cycle: the readout every cycle, the image and the detection only when
  // the window took the last one (it is slow: frames are dropped, the loop does not wait).
  auto publish_cycle = [&](double t_s, std::uint64_t k, const RobotState& st, const Pose& wTc, const Frame& fr,
                           const Detection& det, const PoseResult& pose) {
    CycleReadout r;
    r.t_s = t_s;
    r.cycle = k;
    r.samples = L.sum.samples;
    r.sources = static_cast<int>(det.pairs.size());
    r.tracking = supervisor_->last();
    r.error_mm = servo_->last_error_mm();
    r.error_deg = servo_->last_error_deg();
    r.cmd_linear_mm_s = L.cmd_linear_mm_s;
    r.cmd_angular_deg_s = L.cmd_angular_deg_s;
    r.flange_linear_mm_s = L.flange_linear_mm_s;
    r.flange_angular_deg_s = L.flange_angular_deg_s;
    r.robot_flags = L.robot_flag_bits;
    r.robot_warnings = L.sum.robot_warnings;
    r.source_errors = L.sum.source_errors;
    r.lost_events = supervisor_->counts().lost_events;
    live.fill(r);
    live.publish_point(r);
    if (!live.snapshot_wanted()) return true;
    auto snap = std::make_shared<LiveSnapshot>();
    snap->r = r;
    fr.image.copyTo(snap->image);
    snap->detection = det;
    snap->pose = pose;
    snap->wTf = st.wTf;
    snap->wTc = wTc;
    snap->last_robot_warning = L.sum.last_robot_warning;
    snap->last_source_error = L.sum.last_source_error;
    snap->tuning_error = live.tuning_error();
    if (tuning && !L.call(parts_.detector_name + " last_thresholds()", L.sum.time_detect_s, [&] {
          tuning->last_thresholds(snap->thresholds);
          tuning->last_rejected(snap->rejected);
        }))
      return false;
    if (link && !L.call(parts_.robot_name + " link_state()", L.sum.time_robot_s,
                        [&] { link->link_state(snap->link.emplace()); }))
      return false;
    live.publish(std::move(snap));
    return true;
  };
  const bool pace = options_.pace_real_time && parts_.robot->simulated_robot();
  Frame frame;
  double t = 0, end_t = -1;
  std::uint64_t cycle = 0;
  int errors_in_row = 0, since_record = 0;
  for (; !L.ended; ++cycle) {
    const auto cycle_start = Clock::now();
    if (!L.prologue(t, cycle)) break;
    std::optional<SegmentationSettings> seg_due;
    live.begin_cycle(cycle_start, seg_due);
    if (seg_due && tuning) {
      std::string why;
      if (!L.call(parts_.detector_name + " set_segmentation()", L.sum.time_detect_s,
                  [&] { why = tuning->set_segmentation(*seg_due); }))
        break;
      live.segmentation_result(*seg_due, why);
    }
    if (scene && L.call(parts_.source_name + " finished()", L.sum.time_image_s, [&] {
          if (scene->finished() && end_t < 0) end_t = t + run_.settle_s;
        }) &&
        end_t >= 0 && t >= end_t) {
      L.end(EndReason::Completed, "the simulated operator finished the path");
      break;
    }
    if (L.ended || !L.read(state)) break;
    const Pose wTc = state.wTf * cell_.fTc;
    if (scene && !L.call(parts_.source_name + " set_camera()", L.sum.time_image_s, [&] { scene->set_camera(wTc, t); }))
      break;
    GrabStatus gs = GrabStatus::Error;
    if (!L.call(parts_.source_name + " grab()", L.sum.time_image_s, [&] { gs = parts_.source->grab(frame); })) break;
    if (gs == GrabStatus::EndOfStream) {
      L.end(EndReason::EndOfStream, parts_.source_name + ": no more frames");
      break;
    }
    Detection det;
    PoseResult pose;
    if (gs == GrabStatus::Error) {
      ++L.sum.source_errors;
      std::string why;
      L.call(parts_.source_name + " last_error()", L.sum.time_image_s, [&] { why = parts_.source->last_error(); });
      L.sum.last_source_error = why;
      if (++errors_in_row >= run_.max_source_errors) {
        L.end(EndReason::SourceErrors, parts_.source_name + ": " + std::to_string(errors_in_row) +
                                           " frames in a row could not be read (run.max_source_errors), last: " + why);
        break;
      }
    } else {
      errors_in_row = 0;
      if (!L.call(parts_.detector_name + " detect()", L.sum.time_detect_s, [&] { det = parts_.detector->detect(frame.image); }))
        break;
      if (!det.all_finite()) {
        L.end(EndReason::InvalidOutput, parts_.detector_name + ": a non-finite point or blob centre");
        break;
      }
      if (!L.call(parts_.estimator_name + " estimate()", L.sum.time_pose_s, [&] { pose = parts_.estimator->estimate(det); }))
        break;
      if (pose.ok && !is_finite_rigid(pose.cTg)) {
        L.end(EndReason::InvalidOutput, parts_.estimator_name + ": a non-finite or non-rigid pose ^C T_G");
        break;
      }
    }
    const auto lap0 = Clock::now();
    FlangeTwist cmd;  // a frame that could not be read: the arm holds still, the TOB is not counted lost
    std::string flags = "source_error";
    if (gs == GrabStatus::Ok) {
      cmd = supervisor_->step(det, pose, state.wTf);
      flags = to_string(supervisor_->last());
    }
    L.sum.time_servo_s += seconds_since(lap0);
    L.sum.error_mm_per_cycle.push_back(pose.ok ? servo_->last_error_mm() : NAN);
    L.robot_flags(state.flags, flags);

    const auto lap1 = Clock::now();
    const SceneTruth truth = scene ? scene->truth() : SceneTruth{};
    window.add(t, pose.ok ? std::optional<Pose>(wTc * pose.cTg) : std::nullopt, truth);
    if (++since_record >= live.record_every()) {
      since_record = 0;
      const report::RecordRow row = window.take(t, cycle, static_cast<int>(det.pairs.size()), flags, truth);
      if (live.recording() && !L.record(row)) break;  // not recording: the window's samples are dropped
    }
    L.sum.time_record_s += seconds_since(lap1);
    if (!L.hook(CycleView{t, cycle, state.wTf, wTc, det, pose, supervisor_->last(), truth})) break;
    const double max_v = servo_params_.max_linear_mm_s, max_w = deg2rad(servo_params_.max_angular_deg_s);
    if (!L.command(live.command(cmd, state.wTf, max_v, max_w), max_v, max_w)) break;
    if (live.has_view() && !publish_cycle(t, cycle, state, wTc, frame, det, pose)) break;
    t += L.period_s;
    L.sum.cycles = cycle + 1;
    L.progress(t, cycle, servo_->last_error_mm(), servo_->last_error_deg(), 0, 0);
    if (pace) std::this_thread::sleep_until(cycle_start + std::chrono::duration_cast<Clock::duration>(
                                                              std::chrono::duration<double>(L.period_s)));
  }
  L.sum.simulated_s = t;
  L.sum.final_error_mm = servo_->last_error_mm();
  L.sum.final_error_deg = servo_->last_error_deg();
  L.sum.tracking = supervisor_->counts();
  L.stop_robot();
  signals.reset();
  return finish(L);
}

SessionSummary Session::follow(const PathFollower& follower, const FollowOptions& fo) {
  Loop L(*this, Loop::Mode::Follow);
  L.sum.experiment = "replay";
  // The record names its groups tool_ (the tool tip from the robot's kinematics) and path_ (the target).
  L.open_record(out_dir_, options_.record_name, false, fo.metadata, report::ColumnPrefixes{"tool_", "path_"});
  std::optional<SignalScope> signals;
  if (options_.handle_signals) signals.emplace();
  RobotState state;
  if (L.start(state)) L.prepare_follow(follower, fo, state);

  const double dt = L.period_s;
  const int periods = static_cast<int>(std::ceil(follower.duration_s() / dt)) + static_cast<int>(1.0 / dt);
  // The operator's window may pause the replay: the path's time then stands still and the arm holds.
  const std::shared_ptr<LiveControls>& live = options_.live;
  const bool pace = options_.pace_real_time && parts_.robot->simulated_robot();
  const RobotLink* link = L.window_link();  // for the window's link readout during the replay
  double t = 0;
  int k = 0;
  for (std::uint64_t cycle = 0; !L.ended && k <= periods; ++cycle) {
    const auto cycle_start = Clock::now();
    t = k * dt;
    const bool paused = live && live->values().servo_paused;
    if (!L.prologue(t, cycle) || !L.read(state)) break;
    const Pose wTt_path = follower.tip_target(t);
    report::RecordRow row;
    row.t_s = t;
    row.cycle = cycle;
    row.n_sources = -1;
    row.flags = "replay";
    L.robot_flags(state.flags, row.flags);
    row.X_WG = to_state(state.wTf * follower.fTt());
    row.true_X_WG = to_state(wTt_path);
    if (!paused && !L.record(row)) break;
    const FlangeTwist cmd = paused ? FlangeTwist{} : follower.command(t, dt, state.wTf);
    const Detection none;
    const PoseResult no_pose;
    if (!L.hook(CycleView{t, cycle, state.wTf, state.wTf * cell_.fTc, none, no_pose, Tracking::Lost, SceneTruth{}}))
      break;
    if (!L.command(cmd, kMaxFollowLinear_mm_s, deg2rad(kMaxFollowAngular_deg_s))) break;
    L.sum.cycles = cycle + 1;
    const double tip_mm = ((state.wTf * follower.fTt()).translation() - wTt_path.translation()).norm();
    L.progress(t, cycle, 0, 0, follower.duration_s(), tip_mm);
    if (options_.view) {  // the window's plot and readouts: path time, tip error, speeds
      CycleReadout r;
      r.t_s = t;
      r.cycle = cycle;
      r.samples = L.sum.samples;
      r.error_mm = tip_mm;
      r.cmd_linear_mm_s = L.cmd_linear_mm_s;
      r.cmd_angular_deg_s = L.cmd_angular_deg_s;
      r.flange_linear_mm_s = L.flange_linear_mm_s;
      r.flange_angular_deg_s = L.flange_angular_deg_s;
      r.limit_linear_mm_s = kMaxFollowLinear_mm_s;
      r.limit_angular_deg_s = kMaxFollowAngular_deg_s;
      r.robot_flags = L.robot_flag_bits;
      r.robot_warnings = L.sum.robot_warnings;
      r.servo_paused = paused;
      options_.view->add_point(r);
      if (options_.view->wanted()) {  // the window took the last one: no image (a replay does not look)
        auto snap = std::make_shared<LiveSnapshot>();
        snap->r = r;
        snap->wTf = state.wTf;
        snap->wTc = state.wTf * cell_.fTc;
        snap->last_robot_warning = L.sum.last_robot_warning;
        if (link && !L.call(parts_.robot_name + " link_state()", L.sum.time_robot_s,
                            [&] { link->link_state(snap->link.emplace()); }))
          break;
        options_.view->publish(std::move(snap));
      }
    }
    if (!paused) ++k;
    if (pace) std::this_thread::sleep_until(cycle_start + std::chrono::duration_cast<Clock::duration>(
                                                              std::chrono::duration<double>(L.period_s)));
  }
  if (!L.ended) L.end(EndReason::Completed, "the path was followed to its end");
  L.sum.simulated_s = t;
  L.stop_robot();
  signals.reset();
  return finish(L);
}

}  // namespace humanpt
