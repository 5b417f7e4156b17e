#include "session_runner.hpp"

#include <humanpt/detector_tuning.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/session/replay_params.hpp>

#include <stdexcept>

#include <filesystem>

namespace humanpt::gui {

SessionRunner::SessionRunner(const std::string& config_file, std::string out_dir)
    : config_(Config::load(config_file)),
      out_dir_(std::move(out_dir)),
      servo_(ServoParams::from_config(config_)),
      run_(RunParams::from_config(config_)) {
  if (out_dir_.empty()) out_dir_ = !run_.out_dir.empty() ? run_.out_dir : "results/gui_" + run_.experiment;
  // The detector's starting settings, for the window's widgets: the `detector` section as the plugin
  // reads it is the plugin's business, so ask a detector made from this config.
  // Only the detector: making the robot here could open its serial port or connect to its server.
  const PluginSet plugins(config_);
  const Owned<FeatureDetector> probe = plugins.feature_detector();
  if (DetectorTuning* t = probe->tuning()) seg0_ = t->segmentation();
}

SessionRunner::~SessionRunner() {
  stop();
  join();
}

void SessionRunner::check_cell_free() const {
  if (!cell_guard_) return;
  if (const std::string busy = cell_guard_(); !busy.empty())
    throw std::runtime_error(busy + ": the cell's robot and camera are in use (wait for it or cancel it)");
}

void SessionRunner::start() {
  check_cell_free();
  replaying_ = false;
  SessionOptions so;
  so.out_dir = out_dir_;
  so.pace_real_time = pace_;
  launch_prepare(so);
  session_ = std::make_unique<Session>(config_, SessionParts::teach(config_), so);
  launch([](Session& s) { return s.run(); });
}

void SessionRunner::start_client(std::function<bool(const CycleView&)> on_cycle, const std::string& out_dir) {
  check_cell_free();  // the tip calibration moves the robot too
  replaying_ = false;
  SessionOptions so;
  so.out_dir = out_dir;
  so.pace_real_time = pace_;
  so.write_figures = false;
  so.on_cycle = std::move(on_cycle);
  launch_prepare(so);
  session_ = std::make_unique<Session>(config_, SessionParts::teach(config_), so);
  launch([](Session& s) { return s.run(); });
}

void SessionRunner::start_replay(const std::string& replay_config, const std::string& path_csv, double speed_mm_s) {
  check_cell_free();
  const Config rc = Config::load(replay_config);
  ReplayParams p = ReplayParams::from_config(rc);
  p.speed_mm_s = speed_mm_s;
  auto follower = std::make_unique<PathFollower>(make_follower(p, path_csv));
  SessionOptions so;
  so.out_dir = (std::filesystem::path(out_dir_) / "replay").string();
  so.record_name = "replay.csv";
  so.pace_real_time = pace_;
  launch_prepare(so);  // joins the last run: its follower is free now
  follower_ = std::move(follower);
  session_ = std::make_unique<Session>(rc, SessionParts::robot_only(rc), so);
  FollowOptions fo;
  fo.dry_run = true;  // the window always checks reachability before anything moves
  fo.reach = p.reach;
  fo.metadata = "replay of " + path_csv + "; x_mm.. = tool tip, true_x_mm.. = path";
  replaying_ = true;
  const PathFollower* f = follower_.get();
  launch([f, fo](Session& s) { return s.follow(*f, fo); });
}

std::string SessionRunner::dry_run(const std::string& replay_config, const std::string& path_csv, std::size_t& index) {
  check_cell_free();  // making the robot opens its device (the serial line, the emulator)
  const Config rc = Config::load(replay_config);
  const ReplayParams p = ReplayParams::from_config(rc);
  const PathFollower f = make_follower(p, path_csv);
  const SessionParts parts = SessionParts::robot_only(rc);  // made, not started: nothing moves
  const ArmKinematics* arm = parts.robot->arm_kinematics();
  if (!arm) throw std::runtime_error(parts.robot_name + " offers no arm kinematics: the path cannot be checked");
  const auto bad = calibration::dry_run(f.path(), f.fTt(), *arm, ArmKinematics::JointVector::Zero(arm->joint_count()), p.reach);
  if (!bad) return "";
  index = bad->index;
  return calibration::describe(*bad);
}

void SessionRunner::launch_prepare(SessionOptions& so) {
  if (thread_.joinable()) join();
  finished_ = false;
  summary_.reset();
  error_.clear();
  // A new stop flag for a new run (the last one is sticky); the other settings carry over.
  auto fresh = std::make_shared<LiveControls>();
  const LiveControls::Values v = controls_->values();
  fresh->set_servo_paused(v.servo_paused);
  fresh->set_recording(v.recording);
  if (v.dz_mm) fresh->set_dz_mm(*v.dz_mm);
  if (v.record_every) fresh->set_record_every(*v.record_every);
  if (v.on_loss) fresh->set_on_loss(*v.on_loss);
  if (v.position_only) fresh->set_position_only(*v.position_only);
  fresh->set_speed_scale(v.speed_scale);
  if (v.segmentation) fresh->set_segmentation(*v.segmentation);
  controls_ = fresh;
  view_ = std::make_shared<SnapshotSlot>();
  so.live = controls_;
  so.view = view_;
}

void SessionRunner::launch(std::function<SessionSummary(Session&)> body) {
  Session* s = session_.get();
  thread_ = std::thread([this, s, body] {
    try {
      summary_ = body(*s);
    } catch (const std::exception& e) {  // before the robot started (output folder, placement)
      error_ = e.what();
    }
    finished_ = true;
  });
}

void SessionRunner::stop() {
  if (controls_) controls_->request_stop();
  if (session_) session_->request_stop();
}

void SessionRunner::join() {
  if (thread_.joinable()) thread_.join();
}

std::string SessionRunner::record_path() const {
  const auto p = std::filesystem::path(out_dir_) / "states.csv";
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace humanpt::gui
