// The end of a session: the score, metrics.json, summary.json and the plots, each written whatever
// happened in the loop; a file that cannot be written is named in write_errors, never left half-done.
#include "session_loop.hpp"

#include <humanpt/config.hpp>
#include <humanpt/log.hpp>
#include <humanpt/pipeline.hpp>
#include <humanpt/report/plot.hpp>
#include <humanpt/report/report.hpp>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace humanpt {

const char* to_string(EndReason r) {
  switch (r) {
    case EndReason::Completed: return "completed";
    case EndReason::SampleLimit: return "sample_limit";
    case EndReason::EndOfStream: return "end_of_stream";
    case EndReason::MaxDuration: return "max_duration";
    case EndReason::ClientStopped: return "client_stopped";
    case EndReason::StopRequested: return "stop_requested";
    case EndReason::Signal: return "signal";
    case EndReason::SourceErrors: return "source_errors";
    case EndReason::PluginException: return "plugin_exception";
    case EndReason::InvalidOutput: return "invalid_output";
    case EndReason::Stall: return "stall";
    case EndReason::RobotFault: return "robot_fault";
    case EndReason::RecordingFailed: return "recording_failed";
    case EndReason::StartFailed: return "start_failed";
    case EndReason::Refused: return "refused";
  }
  return "?";
}

bool is_fault(EndReason r) {
  switch (r) {
    case EndReason::SourceErrors: case EndReason::PluginException: case EndReason::InvalidOutput:
    case EndReason::Stall: case EndReason::RobotFault: case EndReason::RecordingFailed:
    case EndReason::StartFailed: case EndReason::Refused:
      return true;
    default:
      return false;
  }
}

int exit_code(EndReason r, int signal_number) {
  if (r == EndReason::Signal) return 128 + (signal_number > 0 ? signal_number : 2);
  if (r == EndReason::StopRequested) return 130;
  if (r == EndReason::StartFailed) return 2;
  if (r == EndReason::Refused) return 4;
  return is_fault(r) ? 3 : 0;
}

namespace {
SessionParts with_robot(const Config& config, const PluginSet& plugins) {
  SessionParts p;
  p.robot_name = config.section("plugins").get<std::string>("robot", p.robot_name);
  p.robot = plugins.robot();
  return p;
}
}  // namespace

SessionParts SessionParts::teach(const Config& config) {
  const PluginSet plugins(config);
  SessionParts p = with_robot(config, plugins);
  const ConfigNode s = config.section("plugins");
  p.source_name = s.get<std::string>("image_source", p.source_name);
  p.detector_name = s.get<std::string>("feature_detector", p.detector_name);
  p.estimator_name = s.get<std::string>("pose_estimator", p.estimator_name);
  p.source = plugins.image_source();
  p.detector = plugins.feature_detector();
  p.estimator = plugins.pose_estimator();
  return p;
}

SessionParts SessionParts::robot_only(const Config& config) { return with_robot(config, PluginSet(config)); }

SessionSummary run_config(const std::string& config_file, SessionOptions options) {
  const Config config = Config::load(config_file);
  Session session(config, SessionParts::teach(config), std::move(options));
  return session.run();
}

namespace {

nlohmann::json seconds_or_null(double s) { return std::isfinite(s) ? nlohmann::json(s) : nlohmann::json(); }

nlohmann::json link_json(const RobotLinkState& k) {
  nlohmann::json j{{"kind", to_string(k.kind)}, {"endpoint", k.endpoint}, {"connected", k.connected},
                   {"last_report_age_s", seconds_or_null(k.last_report_age_s)},
                   {"round_trip_s", seconds_or_null(k.round_trip_s)}, {"sent", k.sent}, {"received", k.received}};
  if (k.kind == LinkKind::Serial) {
    j["late"] = k.late, j["missed"] = k.missed, j["bad_checksum"] = k.bad_checksum, j["resyncs"] = k.resyncs;
  } else {
    j["timeouts"] = k.timeouts, j["bad_replies"] = k.bad_replies, j["stale_replies"] = k.stale_replies;
    j["reconnects"] = k.reconnects;
  }
  if (!k.last_error.empty()) j["last_error"] = k.last_error;
  return j;
}

// The summary as JSON, written to a temporary name and renamed: complete or absent.
void write_summary_json(const std::string& path, const SessionSummary& s) {
  nlohmann::json j;
  j["experiment"] = s.experiment;
  j["end_reason"] = to_string(s.end);
  j["end_detail"] = s.end_detail;
  j["exit_code"] = s.exit_code;
  if (s.signal_number) j["signal"] = SignalScope::name(s.signal_number);
  j["robot_stopped"] = s.robot_stopped;
  if (!s.stop_error.empty()) j["stop_error"] = s.stop_error;
  j["cycles"] = s.cycles;
  j["samples"] = s.samples;
  j["tracking"] = {{"full_cycles", s.tracking.full_cycles}, {"partial_cycles", s.tracking.partial_cycles},
                   {"lost_cycles", s.tracking.lost_cycles}, {"lost_events", s.tracking.lost_events},
                   {"returning_cycles", s.tracking.returning_cycles}};
  j["source_errors"] = s.source_errors;
  if (!s.last_source_error.empty()) j["last_source_error"] = s.last_source_error;
  j["robot_warnings"] = s.robot_warnings;
  if (!s.last_robot_warning.empty()) j["last_robot_warning"] = s.last_robot_warning;
  if (s.link) j["robot_link"] = link_json(*s.link);
  j["max_cmd_linear_mm_s"] = s.max_cmd_linear_mm_s;
  j["max_cmd_angular_deg_s"] = s.max_cmd_angular_deg_s;
  j["max_flange_linear_mm_s"] = s.max_flange_linear_mm_s;
  j["max_flange_angular_deg_s"] = s.max_flange_angular_deg_s;
  j["limit_violations"] = s.limit_violations;
  j["joint_limit_cycles"] = s.joint_limit_cycles;
  j["singular_cycles"] = s.singular_cycles;
  j["simulated_s"] = s.simulated_s;
  j["wall_s"] = s.wall_s;
  j["cpu_s"] = s.cpu_s;
  j["files"] = {{"record", s.csv_path}, {"metrics", s.metrics_path}, {"plots", s.plots}};
  j["write_errors"] = s.write_errors;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::remove(tmp.c_str());
      throw InputError(path + ": cannot write (" + why + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write (" + ec.message() + ")");
  }
}

}  // namespace

SessionSummary Session::finish(Loop& L) {
  SessionSummary& sum = L.sum;
  sum.wall_s = seconds_since(L.wall0);
  sum.cpu_s = static_cast<double>(std::clock() - L.cpu0) / CLOCKS_PER_SEC;
  const std::string dir = out_dir_;
  // The link as the run left it (the robot is stopped by now): what a dropped line or server looked like.
  try {
    if (const RobotLink* k = parts_.robot->link()) k->link_state(sum.link.emplace());
  } catch (const std::exception& e) {
    sum.link.reset();
    logging::warn(parts_.robot_name + " link_state(): " + e.what());
  }
  auto attempt = [&](const std::string& what, auto&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      // A file's writer names its path in the message already; other steps are named here.
      sum.write_errors.push_back(what.empty() ? std::string(e.what()) : what + ": " + e.what());
      return false;
    }
  };
  if (L.mode == Loop::Mode::Teach) {
    attempt("score", [&] { sum.score = report::score_recording(L.rows, L.with_tip, run_.experiment, L.ideal_path); });
  } else if (!L.rows.empty()) {
    attempt("score", [&] {
      report::ErrorTable table = report::compute_errors(L.rows);
      table.state = "X_WT (tool tip vs path)";
      sum.score.table = table;
    });
  }
  const bool write_metrics = sum.score.table.has_value();
  if (write_metrics) {
    sum.metrics_path = dir + "/metrics.json";
    report::MetricsExtra extra{{"cycles", double(sum.cycles)},
                               {"samples", double(sum.samples)},
                               {"lost_cycles", double(sum.tracking.lost_cycles)},
                               {"lost_events", double(sum.tracking.lost_events)},
                               {"partial_cycles", double(sum.tracking.partial_cycles)},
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
    if (!attempt("", [&] {  // the message names metrics.json
          report::write_metrics_json(sum.metrics_path, L.mode == Loop::Mode::Teach ? run_.experiment : "replay",
                                     *sum.score.table, sum.score.deviation, extra,
                                     {{"end_reason", to_string(sum.end)}, {"end_detail", sum.end_detail}});
        }))
      sum.metrics_path.clear();
  }
  if (options_.write_figures && !L.rows.empty())
    attempt("plots", [&] {
      // The plots show the quantity the table scores: the tip P when it is recorded, the tool tip
      // against its path in a replay.
      report::FigureOptions fig;
      fig.use_tip = L.with_tip;
      fig.data_file = sum.csv_path;
      if (L.mode != Loop::Mode::Teach) fig.subject = "tool tip T", fig.reference = "path";
      sum.plots = report::write_paper_figures(L.rows, dir, L.mode == Loop::Mode::Teach ? run_.experiment : "replay", fig);
    });
  sum.exit_code = exit_code(sum.end, sum.signal_number);
  if (!sum.stop_error.empty() && sum.exit_code == 0) sum.exit_code = 3;  // the robot may not have stopped
  sum.summary_path = dir + "/summary.json";
  if (!attempt("", [&] { write_summary_json(sum.summary_path, sum); })) sum.summary_path.clear();
  return sum;
}

}  // namespace humanpt
