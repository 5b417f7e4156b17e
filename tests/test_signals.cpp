// SIGTERM, SIGINT and SIGHUP during a simulated run, a run through the ALTER emulator, a replay and a
// tip calibration, as processes: the robot is stopped once, the files are complete (rows written as
// they come), and the exit code (128 + the signal) tells an interrupted run from a complete one.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>

namespace fs = std::filesystem;
using namespace humanpt::test;

namespace {

const std::string kBin = std::string(HUMANPT_BIN_DIR) + "/humanpt";
const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_signals_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A shipped config with the plugin folder of this build and some lines replaced.
std::string variant(const fs::path& dir, const std::string& base, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read_text(kConfigs + base);
  for (const auto& [from, to] : edits) text = std::regex_replace(text, std::regex(from), to);
  text = std::regex_replace(text, std::regex("plugins:\n"), "plugins:\n  search_path: [" + std::string(HUMANPT_PLUGIN_DIR) + "]\n");
  // Relative paths in the shipped configs are relative to configs/: keep them working from here.
  const fs::path file = dir / base;
  std::ofstream(file) << text;
  return file.string();
}

int csv_rows(const fs::path& csv) { return fs::exists(csv) ? check_csv(csv).rows : 0; }

nlohmann::json summary(const fs::path& out) { return nlohmann::json::parse(read_text(out / "summary.json")); }

// Starts the command, waits for `min_rows` recorded rows, sends `sig`, and checks what every
// interrupted run must leave.
void interrupt_and_check(const std::vector<std::string>& args, const fs::path& dir, const std::string& record,
                         int sig, int min_rows, double timeout_s = 90) {
  const fs::path out = dir / "out";
  std::vector<std::string> argv{kBin};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--out", out.string()});
  Process p(argv, dir);
  ASSERT_TRUE(p.wait_until([&] { return csv_rows(out / record) >= min_rows; }, timeout_s))
      << "no rows recorded in time:\n" << read_text(dir / "proc.err");
  p.signal(sig);
  const Ended e = p.wait(60);
  ASSERT_FALSE(e.timed_out);
  EXPECT_EQ(e.term_signal, 0) << e.err;
  EXPECT_EQ(e.exit_code, 128 + sig) << e.out << e.err;
  const CsvCheck csv = check_csv(out / record);
  EXPECT_GE(csv.rows, min_rows);
  EXPECT_EQ(csv.torn, 0);
  const auto j = summary(out);
  EXPECT_EQ(j["end_reason"], "signal") << j.dump(2);
  EXPECT_EQ(j["exit_code"], 128 + sig);
  EXPECT_TRUE(j["robot_stopped"].get<bool>());
  EXPECT_EQ(j["samples"].get<int>(), csv.rows);  // every row counted is in the file
  EXPECT_NE(e.out.find("interrupted by"), std::string::npos) << e.out;
  if (fs::exists(out / "metrics.json"))  // the metrics say why the run ended, too
    EXPECT_EQ(nlohmann::json::parse(read_text(out / "metrics.json"))["run"]["end_reason"], "signal");
}

}  // namespace

namespace {

enum class Job { SimRun, AlterRun, TipCalibration, Replay };
struct SignalCase {
  const char* name;
  Job job;
  int sig;
};

// Starts the job in `dir` and interrupts it once it has recorded some rows.
void interrupt_job(const SignalCase& c, const fs::path& dir) {
  switch (c.job) {
    case Job::SimRun:
      interrupt_and_check({"run", "--quiet", "--config", variant(dir, "sim_static.yaml", {{"  samples: 106\n", ""}})},
                          dir, "states.csv", c.sig, 5);
      EXPECT_TRUE(fs::exists(dir / "out" / "metrics.json"));  // the table of what was recorded
      break;
    case Job::AlterRun:
      interrupt_and_check({"run", "--quiet", "--config", variant(dir, "alter_emulated_circle.yaml", {})}, dir,
                          "states.csv", c.sig, 3);
      break;
    case Job::TipCalibration:
      interrupt_and_check({"calibrate-tip", "--quiet", "--config", variant(dir, "sim_calibrate_tip.yaml", {})}, dir,
                          "states.csv", c.sig, 3);
      EXPECT_TRUE(fs::exists(dir / "out" / "poses.csv"));  // what was measured is kept
      break;
    case Job::Replay: {
      // A 210 mm line in the trapezium's plane, 15 s at 15 mm/s.
      std::ofstream path(dir / "path.csv");
      path << "s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n";
      for (int i = 0; i <= 30; ++i) path << i * 7 << "," << 60 + 7 * i << ",1378,448,0,0,-90\n";
      path.close();
      interrupt_and_check({"replay", "--quiet", "--config", variant(dir, "sim_replay.yaml", {}),
                           (dir / "path.csv").string()},
                          dir, "replay.csv", c.sig, 40);
      break;
    }
  }
}

const SignalCase kCases[] = {
    {"SimRunSigterm", Job::SimRun, SIGTERM},         {"SimRunSigint", Job::SimRun, SIGINT},
    {"SimRunSighup", Job::SimRun, SIGHUP},           {"AlterRunSigterm", Job::AlterRun, SIGTERM},
    {"AlterRunSigint", Job::AlterRun, SIGINT},       {"TipCalibrationSigterm", Job::TipCalibration, SIGTERM},
    {"TipCalibrationSigint", Job::TipCalibration, SIGINT}, {"ReplaySigterm", Job::Replay, SIGTERM},
    {"ReplaySigint", Job::Replay, SIGINT},
};

class Signals : public ::testing::TestWithParam<SignalCase> {};

}  // namespace

TEST_P(Signals, StopTheRobotOnceKeepTheRowsAndSayWhy) {
  interrupt_job(GetParam(), fresh_dir(GetParam().name));
}

INSTANTIATE_TEST_SUITE_P(EveryJob, Signals, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });
