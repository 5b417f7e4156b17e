// fault_mock: a robot, an image source, a detector and a pose estimator, built as a real plugin library,
// each configurable to fail in any call. The session's fault tests run `humanpt run` on it.
//
// Config (each role's own section; every key optional):
//   image_source: {fault: F}            detector: {fault: F}            pose: {fault: F}
//   robot: {log: FILE, period_s: 0.028, fault: F}
// where F = {call: NAME, kind: KIND, from: N, count: M, stall_s: S}: calls number N .. N+M-1 of NAME
// (1-based; count 0 = every call from N on) fail as KIND:
//   throw   - the call throws (an InputError created in this library)
//   status  - grab: GrabStatus::Error; read/command/start: RobotStatus::Fault
//   warning - read/command: RobotStatus::Warning
//   nan     - detect: a NaN point; estimate: a NaN pose; read: a NaN flange pose
//   stall   - the call sleeps stall_s (default 3 s) first
//   end     - grab: EndOfStream
// NAME is one of create (the factory), grab, detect, estimate, start, read, command, stop.
// The robot appends one line per start/stop (and "command v_mm_s w_deg_s" per command) to `log`, each
// written with one write(2), so that the test can count the stops whatever ends the process.
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/plugin_api.hpp>
#include <humanpt/tob_layout.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

namespace {

using namespace humanpt;

struct Fault {
  std::string call, kind;
  int from = 1, count = 0;
  double stall_s = 3;
  int seen = 0;
  /// Counts one call of `name`; true when this one fails.
  bool hits(const std::string& name) {
    if (name != call) return false;
    ++seen;
    return seen >= from && (count == 0 || seen < from + count);
  }
  static Fault read(const ConfigNode& section) {
    Fault f;
    const ConfigNode n = section.child("fault");
    if (!n.defined()) return f;
    n.check_keys({"call", "kind", "from", "count", "stall_s"});
    f.call = n.require<std::string>("call");
    f.kind = n.require<std::string>("kind");
    f.from = n.get<int>("from", f.from);
    f.count = n.get<int>("count", f.count);
    f.stall_s = n.get<double>("stall_s", f.stall_s);
    return f;
  }
};

// Applies the kinds every call shares; returns the kind for the caller to act on.
std::string strike(Fault& f, const std::string& name) {
  if (!f.hits(name)) return "";
  if (f.kind == "throw") throw InputError("fault_mock: " + name + "() failed as configured");
  if (f.kind == "stall") std::this_thread::sleep_for(std::chrono::duration<double>(f.stall_s));
  return f.kind;
}

const ConfigNode section_of(const ComponentContext& ctx, const char* name, Fault& fault) {
  if (!ctx.config) throw ConfigError("fault_mock: no config");
  const ConfigNode s = ctx.config->section(name);
  if (s.defined()) s.check_keys({"fault", "log", "period_s"});
  fault = Fault::read(s);
  strike(fault, "create");
  return s;
}

class Source final : public ImageSource {
 public:
  explicit Source(const ComponentContext& ctx) { section_of(ctx, "image_source", fault_); }
  GrabStatus grab(Frame& frame) override {
    const std::string k = strike(fault_, "grab");
    if (k == "status") return error_ = "mock camera /dev/mock0: no frame (as configured)", GrabStatus::Error;
    if (k == "end") return GrabStatus::EndOfStream;
    frame.image = cv::Mat::zeros(8, 8, CV_8UC1);
    frame.index = index_++;
    frame.name = "mock";
    return GrabStatus::Ok;
  }
  std::string last_error() const override { return error_; }

 private:
  Fault fault_;
  std::uint64_t index_ = 0;
  std::string error_;
};

// The TOB 600 mm in front of the camera, where the servo wants it: the arm holds still once converged.
Pose tob_pose() { return from_state({5, -3, 610, 2, 1, -1}); }

class Detector final : public FeatureDetector {
 public:
  explicit Detector(const ComponentContext& ctx) : layout_(TobLayout::from_config(ctx.config->section("tob"))) {
    section_of(ctx, "detector", fault_);
  }
  Detection detect(const cv::Mat&) override {
    const std::string k = strike(fault_, "detect");
    Detection d;
    const auto g = layout_.sources_in_g();
    for (int i = 0; i < 3; ++i) {
      SourcePair p;
      p.label = static_cast<SourceLabel>(i);
      p.point_mm = tob_pose() * g[static_cast<std::size_t>(i)];
      d.pairs.push_back(p);
    }
    if (k == "nan") d.pairs[1].point_mm.y() = std::numeric_limits<double>::quiet_NaN();
    return d;
  }

 private:
  TobLayout layout_;
  Fault fault_;
};

class Estimator final : public PoseEstimator {
 public:
  explicit Estimator(const ComponentContext& ctx) { section_of(ctx, "pose", fault_); }
  PoseResult estimate(const Detection& d) override {
    const std::string k = strike(fault_, "estimate");
    PoseResult r;
    r.pairs = d.pairs;
    r.ok = d.pairs.size() == 3;
    r.cTg = tob_pose();
    if (k == "nan") r.cTg.translation().x() = std::numeric_limits<double>::quiet_NaN();
    return r;
  }

 private:
  Fault fault_;
};

class Robot final : public RobotInterface {
 public:
  explicit Robot(const ComponentContext& ctx) {
    const ConfigNode s = section_of(ctx, "robot", fault_);
    period_s_ = s.get<double>("period_s", period_s_);
    if (s.has("log")) {
      const std::string log = ctx.config->resolve_path(s.require<std::string>("log"));
      fd_ = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (fd_ < 0) throw InputError("fault_mock: cannot open the log " + log);
    }
    wTf_ = from_state({800, 0, 600, 0, 90, 0});
  }
  ~Robot() override {
    if (fd_ >= 0) ::close(fd_);
  }
  RobotStatus start() override {
    log("start");
    return strike(fault_, "start") == "status" ? fail("start refused as configured") : RobotStatus::Ok;
  }
  RobotStatus read(RobotState& state) override {
    const std::string k = strike(fault_, "read");
    if (k == "status") return fail("read fault as configured");
    state.wTf = wTf_;
    state.stamp_s = t_s_;
    if (k == "nan") state.wTf.translation().z() = std::numeric_limits<double>::quiet_NaN();
    if (k == "warning") return error_ = "read warning as configured", RobotStatus::Warning;
    return RobotStatus::Ok;
  }
  RobotStatus command(const FlangeTwist& fV) override {
    const std::string k = strike(fault_, "command");
    char line[96];
    std::snprintf(line, sizeof line, "command %.6f %.6f", fV.v_mm_s.norm(), fV.w_rad_s.norm() * 180 / 3.14159265358979);
    log(line);
    if (k == "status") return fail("command fault as configured");
    // A perfect arm: the flange moves by the twist (frame F) over one period.
    Pose d = Pose::Identity();
    d.linear() = rotation_from_vector(fV.w_rad_s * period_s_);
    d.translation() = fV.v_mm_s * period_s_;
    wTf_ = wTf_ * d;
    t_s_ += period_s_;
    if (k == "warning") return error_ = "command warning as configured", RobotStatus::Warning;
    return RobotStatus::Ok;
  }
  void stop() override {
    log("stop");
    strike(fault_, "stop");
  }
  double period_s() const override { return period_s_; }
  std::string last_error() const override { return error_; }

 private:
  RobotStatus fail(const std::string& why) {
    error_ = why;
    return RobotStatus::Fault;
  }
  void log(const std::string& line) {
    if (fd_ < 0) return;
    const std::string l = line + "\n";
    if (::write(fd_, l.data(), l.size()) < 0) error_ = "log write failed";
  }
  Fault fault_;
  int fd_ = -1;
  double period_s_ = 0.028, t_s_ = 0;
  Pose wTf_;
  std::string error_;
};

const ComponentDescriptor kComponents[] = {
    {"source", Role::ImageSource, &make_component<ImageSource, Source>},
    {"detector", Role::FeatureDetector, &make_component<FeatureDetector, Detector>},
    {"estimator", Role::PoseEstimator, &make_component<PoseEstimator, Estimator>},
    {"robot", Role::Robot, &make_component<RobotInterface, Robot>},
};

}  // namespace

HUMANPT_EXPORT_PLUGIN("fault_mock", kComponents)
