// Every fault a plugin can produce, through `humanpt run` as a process on the fault_mock plugin (a real
// shared library): the run ends with the documented exit code, reason and message, stop() is called
// exactly once (the mock robot's own log says so), the CSV has no torn line, summary.json says why.
#include <humanpt/build_speed.hpp>
#include <humanpt/test/process.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using humanpt::test::check_csv;
using humanpt::test::count_lines;
using humanpt::test::Ended;
using humanpt::test::read_text;
using humanpt::test::run_process;

namespace {

struct FaultCase {
  const char* name;
  const char* section;  ///< image_source, detector, pose, robot
  const char* call;
  const char* kind;
  int from;
  int exit_code;
  const char* end_reason;  ///< in summary.json ("" = no summary: refused before the run)
  const char* message;     ///< on stderr
};

bool is_fault_reason(const std::string& r) { return r != "sample_limit" && r != "end_of_stream"; }

std::ostream& operator<<(std::ostream& os, const FaultCase& c) { return os << c.name; }

const FaultCase kCases[] = {
    {"source_throws", "image_source", "grab", "throw", 7, 3, "plugin_exception", "grab() failed as configured"},
    {"source_errors", "image_source", "grab", "status", 7, 3, "source_errors", "/dev/mock0: no frame"},
    {"source_stalls", "image_source", "grab", "stall", 7, 3, "stall", "grab() took"},
    {"source_ends", "image_source", "grab", "end", 7, 0, "end_of_stream", ""},
    {"source_factory_throws", "image_source", "create", "throw", 1, 2, "", "create() failed as configured"},
    {"detector_throws", "detector", "detect", "throw", 7, 3, "plugin_exception", "detect() failed as configured"},
    {"detector_nan", "detector", "detect", "nan", 7, 3, "invalid_output", "non-finite point"},
    {"detector_stalls", "detector", "detect", "stall", 7, 3, "stall", "detect() took"},
    {"estimator_throws", "pose", "estimate", "throw", 7, 3, "plugin_exception", "estimate() failed as configured"},
    {"estimator_nan", "pose", "estimate", "nan", 7, 3, "invalid_output", "non-finite or non-rigid pose"},
    {"estimator_stalls", "pose", "estimate", "stall", 7, 3, "stall", "estimate() took"},
    {"robot_start_fault", "robot", "start", "status", 1, 2, "start_failed", "start refused as configured"},
    {"robot_start_throws", "robot", "start", "throw", 1, 3, "plugin_exception", "start() failed as configured"},
    {"robot_read_fault", "robot", "read", "status", 9, 3, "robot_fault", "read fault as configured"},
    {"robot_read_throws", "robot", "read", "throw", 9, 3, "plugin_exception", "read() failed as configured"},
    {"robot_read_nan", "robot", "read", "nan", 9, 3, "invalid_output", "non-finite or non-rigid flange pose"},
    {"robot_read_stalls", "robot", "read", "stall", 9, 3, "stall", "read() took"},
    {"robot_read_warns", "robot", "read", "warning", 9, 0, "sample_limit", "read warning as configured"},
    {"robot_command_fault", "robot", "command", "status", 9, 3, "robot_fault", "command fault as configured"},
    {"robot_command_throws", "robot", "command", "throw", 9, 3, "plugin_exception", "command() failed as configured"},
    {"robot_command_stalls", "robot", "command", "stall", 9, 3, "stall", "command() took"},
    {"robot_stop_throws", "robot", "stop", "throw", 1, 3, "sample_limit", "stop() threw"},
};

class SessionFaults : public ::testing::TestWithParam<FaultCase> {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("humanpt_faults_" + std::string(GetParam().name));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  std::string config(const FaultCase& c) const {
    const fs::path file = dir / "config.yaml";
    std::ofstream out(file);
    out << "plugins:\n  search_path: [" << FAULT_MOCK_DIR << "]\n"
        << "  image_source: fault_mock:source\n  feature_detector: fault_mock:detector\n"
        << "  pose_estimator: fault_mock:estimator\n  robot: fault_mock:robot\n"
        << "run: {samples: 6, record_every: 5, max_call_s: 1.0, max_source_errors: 5}\n";
    const std::string fault = std::string("fault: {call: ") + c.call + ", kind: " + c.kind +
                              ", from: " + std::to_string(c.from) + ", stall_s: " +
                              std::to_string(1.6 * humanpt::kBuildSlowdown) + "}";  // past max_call_s, which a sanitizer build scales
    if (std::string(c.section) == "robot") {
      out << "robot: {log: robot.log, " << fault << "}\n";
    } else {
      out << "robot: {log: robot.log}\n" << c.section << ": {" << fault << "}\n";
    }
    return file.string();
  }
};

}  // namespace

TEST_P(SessionFaults, EndsWithTheDocumentedCodeAndStopsTheRobotOnce) {
  const FaultCase& c = GetParam();
  const Ended e = run_process({std::string(HUMANPT_BIN_DIR) + "/humanpt", "run", "--quiet", "--config", config(c),
                               "--out", (dir / "out").string()},
                              dir, 60);
  ASSERT_FALSE(e.timed_out);
  EXPECT_EQ(e.term_signal, 0) << "killed by a signal\n" << e.err;
  EXPECT_EQ(e.exit_code, c.exit_code) << e.out << e.err;
  if (*c.message) EXPECT_NE(e.err.find(c.message), std::string::npos) << e.err;
  const fs::path log = dir / "robot.log";
  const int starts = count_lines(log, "start"), stops = count_lines(log, "stop");
  if (starts > 0) EXPECT_EQ(stops, 1) << read_text(log);
  else EXPECT_EQ(stops, 0) << read_text(log);  // never started (a factory failed): nothing to stop
  if (!*c.end_reason) {
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
    return;
  }
  EXPECT_EQ(starts, 1);
  const auto j = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(j["end_reason"], c.end_reason) << j.dump(2);
  EXPECT_EQ(j["exit_code"], c.exit_code);
  EXPECT_TRUE(j["robot_stopped"].get<bool>());
  if (*c.message && is_fault_reason(c.end_reason))
    EXPECT_NE(j["end_detail"].get<std::string>().find(c.message), std::string::npos) << j.dump(2);
  if (std::string(c.end_reason) == "start_failed") {
    EXPECT_FALSE(fs::exists(dir / "out" / "states.csv"));  // nothing recorded: no record file left
    EXPECT_FALSE(fs::exists(dir / "out" / "states.csv-metadata.json"));  // nor its sidecar
  } else {
    const auto csv = check_csv(dir / "out" / "states.csv");
    EXPECT_TRUE(csv.has_header);
    EXPECT_EQ(csv.torn, 0);
    EXPECT_EQ(csv.rows, j["samples"].get<int>());
  }
  // No command after the fault: each command line of the log is a finite twist within the limits.
  std::stringstream ss(read_text(log));
  std::string word;
  double v = 0, w = 0;
  while (ss >> word)
    if (word == "command") {
      ss >> v >> w;
      EXPECT_TRUE(std::isfinite(v) && std::isfinite(w));
      EXPECT_LE(v, 100 + 1e-9);
      EXPECT_LE(w, 60 + 1e-9);
    }
}

INSTANTIATE_TEST_SUITE_P(EveryPluginCall, SessionFaults, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

// A full disk while recording: the run ends with recording_failed, the robot is stopped once, and the
// record file keeps every whole row written before (no torn line).
TEST(SessionFullDisk, RecordingFailsCleanlyAndKeepsTheRows) {
  humanpt::test::SmallTmpfs disk("24k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not();
  const fs::path dir = fs::temp_directory_path() / "humanpt_faults_full_disk";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "config.yaml";
  std::ofstream(cfg) << "plugins:\n  search_path: [" << FAULT_MOCK_DIR << "]\n"
                     << "  image_source: fault_mock:source\n  feature_detector: fault_mock:detector\n"
                     << "  pose_estimator: fault_mock:estimator\n  robot: fault_mock:robot\n"
                     << "run: {samples: 100000, record_every: 1}\nrobot: {log: robot.log}\n";
  const Ended e = run_process({std::string(HUMANPT_BIN_DIR) + "/humanpt", "run", "--quiet", "--config", cfg.string(),
                               "--out", disk.dir()},
                              dir, 60);
  ASSERT_FALSE(e.timed_out);
  EXPECT_EQ(e.term_signal, 0) << e.err;
  EXPECT_EQ(e.exit_code, 3) << e.out << e.err;
  EXPECT_NE(e.err.find("recording_failed"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("No space left on device"), std::string::npos) << e.err;
  EXPECT_EQ(count_lines(dir / "robot.log", "stop"), 1);
  const auto csv = check_csv(fs::path(disk.dir()) / "states.csv");
  EXPECT_GT(csv.rows, 50);  // 24 kB hold some 150 rows
  EXPECT_EQ(csv.torn, 0);
  // The summary could not be written either: it is reported, not claimed.
  EXPECT_NE(e.err.find("not written"), std::string::npos) << e.err;
  EXPECT_EQ(e.out.find("summary.json"), std::string::npos) << e.out;
  // ... and named once, with the reason (the writer's message holds the path; it was given twice).
  const std::string summary = disk.dir() + "/summary.json";
  const std::size_t first = e.err.find("not written: " + summary + ": cannot write");
  ASSERT_NE(first, std::string::npos) << e.err;
  EXPECT_EQ(e.err.find(summary, first + summary.size()), std::string::npos) << e.err;
}
