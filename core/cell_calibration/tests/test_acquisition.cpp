// Acquisition: on the simulator (the arm moved through generated stations, the complex image captured and
// the TOB seen as the simulator's truth says), and on the fault_mock plugin (every exit path leaves the
// robot stopped once: the mock robot's own log counts the stops).
#include <humanpt/build_speed.hpp>
#include <humanpt/cell_calibration/acquisition.hpp>
#include <humanpt/cell_calibration/stations.hpp>

#include "sim_cell.hpp"

#include <humanpt/errors.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace humanpt::cellcal {
namespace {

TEST(Acquisition, SimulatedArmVisitsStationsWithinLimitsAndSeesTheTob) {
  const Config c = test::sim_config();
  SessionParts parts = SessionParts::teach(c);
  const Pose wTt = test::sim_tob(c), fTc = CellParams::from_config(c).fTc;
  StationSpec spec;
  spec.count = 4;
  const ArmKinematics* arm = parts.robot->arm_kinematics();
  ASSERT_NE(arm, nullptr);
  const StationSet set = generate_stations(spec, wTt, fTc, *arm, ArmKinematics::JointVector::Zero(6));
  std::vector<Pose> goals;
  for (const auto& s : set.stations) goals.push_back(s.wTf);
  AcquisitionOptions o;
  o.frames = 2;
  o.handle_signals = false;
  int seen = 0;
  const AcquisitionResult r = acquire(parts, goals, fTc, o, [&](const StationCapture&) { ++seen; });
  ASSERT_TRUE(r.completed()) << r.end_detail;
  EXPECT_TRUE(r.robot_stopped);
  EXPECT_EQ(seen, 4);
  ASSERT_EQ(r.captures.size(), 4u);
  EXPECT_EQ(r.complete_count(), 4);
  // Never faster than the paper's controller (measured from the robot's own poses, per period).
  EXPECT_LE(r.max_cmd_linear_mm_s, 100 + 1e-9);
  EXPECT_LE(r.max_cmd_angular_deg_s, 60 + 1e-9);
  EXPECT_LE(r.max_flange_linear_mm_s, 100 * 1.02);
  EXPECT_LE(r.max_flange_angular_deg_s, 60 * 1.02);
  EXPECT_GT(r.max_flange_linear_mm_s, 10) << "the arm really moved between stations";
  for (const StationCapture& s : r.captures) {
    EXPECT_TRUE(s.reached) << s.problem;
    EXPECT_LE(s.reach_error_mm, o.arrive_mm + 1e-9);
    ASSERT_EQ(s.frames.size(), 2u);
    EXPECT_EQ(s.frames[0].image.type(), CV_8UC1);
    ASSERT_TRUE(s.truths[0].valid);
    // The pose estimator's ^C T_G against the simulator's: the camera is where ^W T_F ^F T_C puts it.
    const Pose cTg_true = (s.wTf * fTc).inverse() * s.truths[0].wTg;
    EXPECT_LT((s.poses[0].cTg.translation() - cTg_true.translation()).norm(), 1.0);
    EXPECT_LT(rotation_angle_deg(s.poses[0].cTg.linear(), cTg_true.linear()), 0.5);
  }
}

TEST(Acquisition, SceneToldTheTrueMountSeesItNotTheNominal) {
  // The simulated scene is told the as-built mount (scene_fTc); the estimator then sees the TOB where
  // that mount puts it, not where the nominal one would: what the calibration must find.
  const Config c = test::sim_config();
  SessionParts parts = SessionParts::teach(c);
  const Pose fTc = CellParams::from_config(c).fTc;
  const Pose fTc_true = fTc * from_state({3, -2, 1.5, 0.4, -0.3, 0.2});
  const Pose wTt = test::sim_tob(c);
  const Pose wTf = wTt * Pose(Eigen::Translation3d(0, 0, -600)) * fTc.inverse();
  AcquisitionOptions o;
  o.handle_signals = false;
  o.scene_fTc = fTc_true;
  const AcquisitionResult r = acquire(parts, {wTf}, fTc, o);
  ASSERT_TRUE(r.completed()) << r.end_detail;
  ASSERT_EQ(r.complete_count(), 1);
  const StationCapture& s = r.captures[0];
  const Pose cTg_true = (s.wTf * fTc_true).inverse() * s.truths[0].wTg;
  EXPECT_LT((s.poses[0].cTg.translation() - cTg_true.translation()).norm(), 1.0);
  const Pose cTg_nominal = (s.wTf * fTc).inverse() * s.truths[0].wTg;
  EXPECT_GT((s.poses[0].cTg.translation() - cTg_nominal.translation()).norm(), 2.0);
}

// The fault_mock plugin, with its robot's log.
struct Mock {
  fs::path dir, log;
  Config config;
  explicit Mock(const std::string& name, const std::string& robot_fault = "")
      : dir(fs::temp_directory_path() / ("humanpt_acq_" + name + "_" + std::to_string(::getpid()))), log(dir / "robot.log"), config(make(robot_fault)) {}
  ~Mock() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  Config make(const std::string& fault) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::string robot = "robot: {log: " + log.string() + (fault.empty() ? "" : ", fault: " + fault) + "}\n";
    return Config::from_string("plugins:\n  search_path: [" + std::string(FAULT_MOCK_DIR) +
                                   "]\n  image_source: fault_mock:source\n  feature_detector: fault_mock:detector\n"
                                   "  pose_estimator: fault_mock:estimator\n  robot: fault_mock:robot\n" + robot,
                               (dir / "config.yaml").string());
  }
  int count(const std::string& word) const {
    std::ifstream in(log);
    int n = 0;
    for (std::string line; std::getline(in, line);) n += line.rfind(word, 0) == 0;
    return n;
  }
};

std::vector<Pose> mock_stations() {
  const Pose start = from_state({800, 0, 600, 0, 90, 0});  // where the mock robot starts
  return {start * from_state({20, 0, 0, 5, 0, 0}), start * from_state({0, 30, 10, 0, 5, 3})};
}

AcquisitionOptions quiet() {
  AcquisitionOptions o;
  o.handle_signals = false;
  o.settle_s = 0.1;
  return o;
}

TEST(AcquisitionExits, CompletedRunStopsOnce) {
  Mock m("ok");
  SessionParts parts = SessionParts::teach(m.config);
  const AcquisitionResult r = acquire(parts, mock_stations(), Pose::Identity(), quiet());
  EXPECT_TRUE(r.completed()) << r.end_detail;
  EXPECT_EQ(r.captures.size(), 2u);
  EXPECT_TRUE(r.captures[0].reached);
  EXPECT_EQ(m.count("stop"), 1);
  EXPECT_EQ(r.exit_code(), 0);
}

TEST(AcquisitionExits, RobotFaultThrowAndStallEachStopOnce) {
  const struct {
    const char* name;
    const char* fault;
    EndReason end;
    const char* message;
  } cases[] = {
      {"read_fault", "{call: read, kind: status, from: 15}", EndReason::RobotFault, "read fault as configured"},
      {"command_throws", "{call: command, kind: throw, from: 10}", EndReason::PluginException, "command() failed"},
      {"read_nan", "{call: read, kind: nan, from: 12}", EndReason::InvalidOutput, "non-finite"},
      {"command_stalls", "{call: command, kind: stall, from: 5, stall_s: 0.4}", EndReason::Stall, "command() took"},
      {"start_fault", "{call: start, kind: status, from: 1}", EndReason::StartFailed, "cannot start"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    Mock m(k.name, k.fault);
    SessionParts parts = SessionParts::teach(m.config);
    AcquisitionOptions o = quiet();
    o.max_call_s = 0.3 / kBuildSlowdown;  // the limit as checked: a sanitizer build scales it (the mock's calls take ms)
    const AcquisitionResult r = acquire(parts, mock_stations(), Pose::Identity(), o);
    EXPECT_EQ(r.end, k.end) << r.end_detail;
    EXPECT_NE(r.end_detail.find(k.message), std::string::npos) << r.end_detail;
    EXPECT_TRUE(r.robot_stopped);
    EXPECT_EQ(m.count("stop"), 1);
    EXPECT_NE(r.exit_code(), 0);
  }
}

TEST(AcquisitionExits, NonFiniteStationIsRefusedBeforeAnyMotion) {
  Mock m("nan_station");
  SessionParts parts = SessionParts::teach(m.config);
  std::vector<Pose> st = mock_stations();
  st[1].translation().x() = std::numeric_limits<double>::quiet_NaN();
  const AcquisitionResult r = acquire(parts, st, Pose::Identity(), quiet());
  EXPECT_EQ(r.end, EndReason::Refused);
  EXPECT_NE(r.end_detail.find("station 1"), std::string::npos) << r.end_detail;
  EXPECT_EQ(m.count("command"), 0) << "nothing moved";
  EXPECT_EQ(m.count("stop"), 1);
  EXPECT_EQ(r.exit_code(), 4);
}

TEST(AcquisitionExits, SignalAndStopFlagAndThrowingClientStopOnce) {
  {
    Mock m("signal");
    SessionParts parts = SessionParts::teach(m.config);
    AcquisitionOptions o = quiet();
    o.handle_signals = true;
    const AcquisitionResult r =
        acquire(parts, mock_stations(), Pose::Identity(), o, [](const StationCapture&) { std::raise(SIGINT); });
    EXPECT_EQ(r.end, EndReason::Signal) << r.end_detail;
    EXPECT_EQ(r.captures.size(), 1u);
    EXPECT_EQ(m.count("stop"), 1);
    EXPECT_EQ(r.exit_code(), 128 + SIGINT);
  }
  {
    Mock m("flag");
    SessionParts parts = SessionParts::teach(m.config);
    std::atomic<bool> stop{false};
    AcquisitionOptions o = quiet();
    o.stop_flag = &stop;
    const AcquisitionResult r =
        acquire(parts, mock_stations(), Pose::Identity(), o, [&](const StationCapture&) { stop = true; });
    EXPECT_EQ(r.end, EndReason::StopRequested);
    EXPECT_EQ(m.count("stop"), 1);
  }
  {
    Mock m("client_throws");
    SessionParts parts = SessionParts::teach(m.config);
    const AcquisitionResult r = acquire(parts, mock_stations(), Pose::Identity(), quiet(),
                                        [](const StationCapture&) { throw std::runtime_error("disk full"); });
    EXPECT_EQ(r.end, EndReason::ClientStopped);
    EXPECT_NE(r.end_detail.find("disk full"), std::string::npos);
    EXPECT_EQ(m.count("stop"), 1);
  }
}

}  // namespace
}  // namespace humanpt::cellcal

namespace humanpt::cellcal {
namespace {

TEST(Acquisition, WithoutADetectorOnlyFramesAndPosesAreTaken) {
  // The board acquisition of the live hand-eye: the caller detects the board in the frames.
  const Config c = test::sim_config();
  SessionParts parts = SessionParts::teach(c);
  parts.detector = nullptr;
  parts.estimator = nullptr;
  const Pose fTc = CellParams::from_config(c).fTc;
  const Pose wTf = test::sim_tob(c) * Pose(Eigen::Translation3d(0, 0, -600)) * fTc.inverse();
  AcquisitionOptions o;
  o.handle_signals = false;
  o.frames = 2;
  const AcquisitionResult r = acquire(parts, {wTf}, fTc, o);
  ASSERT_TRUE(r.completed()) << r.end_detail;
  ASSERT_EQ(r.captures.size(), 1u);
  EXPECT_TRUE(r.captures[0].captured);
  EXPECT_EQ(r.captures[0].frames.size(), 2u);
  EXPECT_TRUE(r.captures[0].detections.empty());
  EXPECT_FALSE(r.captures[0].complete());
  EXPECT_TRUE(r.robot_stopped);
}

TEST(CellCalibrationConfig, AMisspeltTruthKeyIsNamedWithItsLine) {
  const Config c = test::sim_config("cell_calibration:\n  truth:\n    psvs: {baseline: 100.2}\n");
  try {
    CellCalibrationConfig::from_config(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("baseline"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sim_static.yaml:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace humanpt::cellcal
