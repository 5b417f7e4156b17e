#include "session_runner.hpp"

#include <humanpt/detector_tuning.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/pipeline.hpp>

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

void SessionRunner::start() {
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

  SessionOptions so;
  so.out_dir = out_dir_;
  so.live = controls_;
  so.view = view_;
  so.pace_real_time = pace_;
  session_ = std::make_unique<Session>(config_, SessionParts::teach(config_), so);
  Session* s = session_.get();
  thread_ = std::thread([this, s] {
    try {
      summary_ = s->run();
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
  if (summary_ && !summary_->csv_path.empty()) return summary_->csv_path;
  const auto p = std::filesystem::path(out_dir_) / "states.csv";
  return std::filesystem::exists(p) ? p.string() : std::string();
}

}  // namespace humanpt::gui
