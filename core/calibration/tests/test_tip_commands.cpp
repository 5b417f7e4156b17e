// Integration: `humanpt calibrate-tip` and `humanpt replay` as processes, on the simulator.
#include <humanpt/report/error_stats.hpp>
#include <humanpt/report/paper_tables.hpp>
#include <humanpt/report/recorder.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace {
const std::string kBin = HUMANPT_BIN_DIR "/humanpt";
const std::string kSrc = HUMANPT_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string out;
};
Result run(const std::string& args) {
  Result r;
  FILE* p = popen((kBin + " " + args + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = p ? pclose(p) : -1;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
std::string temp(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/tip_commands_" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}
// A short trapezium (b1 100, b2 80, h 20 mm) in the plane of the paper's experiment 3.
void write_trapezium(const std::string& path, double far_y_mm = 0) {
  std::ofstream f(path);
  f << "s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n";
  const double x[] = {110, 210, 200, 120, 110}, z[] = {448, 448, 468, 468, 448}, s[] = {0, 100, 122.36, 202.36, 224.72};
  for (int i = 0; i < 5; ++i) f << s[i] << "," << x[i] << "," << (i == 3 && far_y_mm ? far_y_mm : 1378) << "," << z[i]
                                << ",0,0,-90\n";
}
}  // namespace

TEST(CalibrateTip, SimulatedPivotWithin05mmFrom30Poses) {
  const std::string out = temp("cal");
  const Result r = run("calibrate-tip --quiet --config " + kSrc + "/configs/sim_calibrate_tip.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  double err_mm = 1e9;
  std::ifstream(out + "/calibration_error.txt") >> err_mm;
  EXPECT_LT(err_mm, 0.5) << r.out;
  std::ifstream y(out + "/tob_tip.yaml");
  const std::string text((std::istreambuf_iterator<char>(y)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("tip: ["), std::string::npos);
  EXPECT_NE(text.find("method: pivot_ls"), std::string::npos);
  EXPECT_NE(text.find("poses: 30"), std::string::npos);
}

TEST(Replay, ShortTrapeziumBeatsTable3) {
  const std::string out = temp("replay");
  write_trapezium(out + "/path.csv");
  const Result r = run("replay --quiet --config " + kSrc + "/configs/sim_replay.yaml " + out + "/path.csv --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto rows = humanpt::report::read_records(out + "/replay.csv");
  const auto table = humanpt::report::compute_errors(rows);
  const auto& paper = humanpt::report::paper_table("trapezium");
  for (std::size_t i = 0; i < 6; ++i) EXPECT_LT(table.mae[i], paper.mae[i]) << humanpt::report::kAxisNames[i];
  EXPECT_TRUE(std::filesystem::exists(out + "/replay_y_vs_x.png"));
  // Tool speed along the path within the replay limit (15 mm/s) plus feedback slack, every period.
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double dx = rows[k].X_WG->x_mm - rows[k - 1].X_WG->x_mm, dz = rows[k].X_WG->z_mm - rows[k - 1].X_WG->z_mm;
    ASSERT_LT(std::hypot(dx, dz) / (rows[k].t_s - rows[k - 1].t_s), 15.5) << "period " << k;
  }
}

TEST(Replay, RefusesAnUnreachablePathNamingTheSample) {
  const std::string out = temp("far");
  write_trapezium(out + "/path.csv", 4378);  // sample 3 three metres further away
  const Result r = run("replay --quiet --config " + kSrc + "/configs/sim_replay.yaml " + out + "/path.csv --out " + out);
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("refused"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sample 3 ("), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("between samples 2 and 3"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out + "/replay.csv"));
}

TEST(Replay, BadPathFileNamesTheLine) {
  const std::string out = temp("bad");
  std::ofstream(out + "/path.csv") << "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,1,2,3,4,5,6\n1,x,2,3,4,5,6\n";
  const Result r = run("replay --quiet --config " + kSrc + "/configs/sim_replay.yaml " + out + "/path.csv");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("path.csv:3: column 'x_mm': not a number: 'x'"), std::string::npos) << r.out;
}
