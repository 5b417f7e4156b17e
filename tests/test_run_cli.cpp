// `humanpt run` as a process: Ctrl-C still gives the report and a complete CSV; a kill loses no
// written line; metrics.json has the documented shape.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";

struct Child {
  pid_t pid;
  std::string out_file;
};

// Starts humanpt run with stdout to a file; a static TOB without a sample limit runs for minutes.
Child start(const fs::path& dir, const std::string& config) {
  Child c{-1, (dir / "stdout.txt").string()};
  c.pid = fork();
  if (c.pid == 0) {
    std::freopen(c.out_file.c_str(), "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl((kBin + "/humanpt").c_str(), "humanpt", "run", "--config", config.c_str(), "--out",
          (dir / "out").string().c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return c;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int data_lines(const std::string& csv, std::size_t* fields_bad) {
  std::stringstream ss(read(csv));
  std::string line;
  int n = 0;
  *fields_bad = 0;
  while (std::getline(ss, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("t_s", 0) == 0) continue;
    ++n;
    if (std::count(line.begin(), line.end(), ',') != 15) ++*fields_bad;  // 16 columns without a tip
  }
  return n;
}

// Waits until the run has written more than `rows` state vectors (a fixed sleep fails on a loaded
// machine, where starting the simulator alone can take seconds); false after `timeout_s`.
bool wait_for_rows(const fs::path& csv, int rows, double timeout_s) {
  for (double t = 0; t < timeout_s; t += 0.05) {
    std::size_t bad = 0;
    if (fs::exists(csv) && data_lines(csv.string(), &bad) > rows) return true;
    usleep(50 * 1000);
  }
  return false;
}

std::string long_static_config(const fs::path& dir) {
  std::string text = read(kConfigs + "sim_static.yaml");
  text.replace(text.find("  samples: 106\n"), 15, "");
  const fs::path file = dir / "long_static.yaml";
  std::ofstream(file) << text;
  return file.string();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_run_cli_" + name + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(RunCli, CtrlCStillPrintsTheReportAndKeepsEveryRow) {
  const fs::path dir = temp_dir("int");
  const Child c = start(dir, long_static_config(dir));
  const bool started = wait_for_rows(dir / "out/states.csv", 5, 120);
  kill(c.pid, SIGINT);
  int status = 0;
  waitpid(c.pid, &status, 0);
  ASSERT_TRUE(started) << "no 6 rows in states.csv within 120 s";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);  // 128 + SIGINT: not a complete run
  const std::string out = read(c.out_file);
  EXPECT_NE(out.find("interrupted by SIGINT"), std::string::npos) << out;
  EXPECT_NE(out.find("MAE"), std::string::npos) << out;
  std::size_t bad = 0;
  const int rows = data_lines((dir / "out/states.csv").string(), &bad);
  EXPECT_GT(rows, 5);
  EXPECT_EQ(bad, 0u);
  EXPECT_NE(out.find(std::to_string(rows) + " state vectors"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "out/metrics.json"));
  fs::remove_all(dir);
}

TEST(RunCli, KillLosesNoWrittenRow) {
  const fs::path dir = temp_dir("kill");
  const Child c = start(dir, long_static_config(dir));
  const bool started = wait_for_rows(dir / "out/states.csv", 5, 120);
  kill(c.pid, SIGKILL);
  int status = 0;
  waitpid(c.pid, &status, 0);
  ASSERT_TRUE(started) << "no 6 rows in states.csv within 120 s";
  std::size_t bad = 0;
  const int rows = data_lines((dir / "out/states.csv").string(), &bad);
  EXPECT_GT(rows, 5);
  EXPECT_EQ(bad, 0u);  // every line that reached the file is whole
  fs::remove_all(dir);
}

TEST(RunCli, MetricsJsonHasTheDocumentedKeys) {
  const fs::path dir = temp_dir("json");
  const Child c = start(dir, kConfigs + "sim_static.yaml");
  int status = 0;
  waitpid(c.pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read(c.out_file);
  const auto j = nlohmann::json::parse(read((dir / "out/metrics.json").string()));
  for (const char* row : {"ME", "MAE", "MaxE", "SD"})
    for (const char* axis : {"x", "y", "z", "yaw", "pitch", "roll"})
      EXPECT_TRUE(j["table"][row][axis].is_number()) << row << " " << axis;
  EXPECT_EQ(j["experiment"], "static");
  for (const char* png : {"static_y_vs_x.png", "static_z_vs_y.png", "static_position.png", "static_angles.png"})
    EXPECT_GT(fs::file_size(dir / "out" / png), 1000u) << png;
  fs::remove_all(dir);
}
