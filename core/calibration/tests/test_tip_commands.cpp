// Integration: `humanpt calibrate-tip` and `humanpt replay` as processes, on the simulator.
#include <humanpt/report/error_stats.hpp>
#include <humanpt/report/paper_tables.hpp>
#include <humanpt/report/recorder.hpp>

#include <humanpt/test/process.hpp>
#include <humanpt/test/python_csv.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <sstream>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace {
const std::string kBin = HUMANPT_BIN_DIR "/humanpt";
const std::string kSrc = HUMANPT_SOURCE_DIR;

using Result = humanpt::test::Shell;
Result run(const std::string& args) { return humanpt::test::run_shell(kBin + " " + args); }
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

// The shipped config with some lines changed, written next to the test's output.
std::string variant(const std::string& dir, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(kSrc + "/configs/sim_calibrate_tip.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const std::string file = dir + "/config.yaml";
  std::ofstream(file) << text;
  return file;
}

std::string read_text(const std::string& file) {
  std::ifstream y(file);
  return std::string((std::istreambuf_iterator<char>(y)), std::istreambuf_iterator<char>());
}

// Tool-tip speed in the trapezium's x-z plane over replay period k (k >= 1), mm/s.
double tool_speed_mm_s(const std::vector<humanpt::report::RecordRow>& rows, std::size_t k) {
  const double dx = rows[k].X_WG->x_mm - rows[k - 1].X_WG->x_mm, dz = rows[k].X_WG->z_mm - rows[k - 1].X_WG->z_mm;
  return std::hypot(dx, dz) / (rows[k].t_s - rows[k - 1].t_s);
}

Result calibrate(const std::string& config, const std::string& out) {
  return run("calibrate-tip --quiet --config " + config + " --out " + out);
}

// The tip error against the simulator's world.tip_mm, as the command wrote it.
double calibration_error_mm(const std::string& out) {
  std::ifstream in(out + "/calibration_error.json");
  if (!in) return 1e9;
  return nlohmann::json::parse(in).at("tip_error_mm").get<double>();
}

// Every CSV the command wrote loads in pandas and numpy with their default arguments.
void expect_loads_in_python(const std::string& csv, const std::string& first_columns, long rows) {
  if (!humanpt::test::have_pandas()) {
    std::printf("SKIPPED pandas check of %s: python3-pandas / python3-numpy not installed\n", csv.c_str());
    return;
  }
  const humanpt::test::PythonCsv py = humanpt::test::load_with_pandas_and_numpy(csv);
  ASSERT_TRUE(py.ok) << csv << ": " << py.error;
  EXPECT_EQ(py.columns.rfind(first_columns, 0), 0u) << csv << ": " << py.columns;
  if (rows >= 0) EXPECT_EQ(py.pandas_rows, rows) << csv;
  EXPECT_EQ(py.numpy_rows, py.pandas_rows) << csv;
  EXPECT_TRUE(py.same_names) << csv;
  EXPECT_TRUE(std::filesystem::exists(csv + "-metadata.json")) << csv;
}

TEST(CalibrateTip, LivePivotWithin05mmFrom30Poses) {
  const std::string out = temp("cal");
  const Result r = calibrate(kSrc + "/configs/sim_calibrate_tip.yaml", out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(calibration_error_mm(out), 0.5) << r.out;
  const std::string text = read_text(out + "/tob_tip.yaml");
  EXPECT_NE(text.find("tip: ["), std::string::npos);
  EXPECT_NE(text.find("method: pivot_ls"), std::string::npos);
  EXPECT_NE(text.find("poses: 30"), std::string::npos);
  // The mark on P' was measured (eq. 10-11) and the paper's eq. 12-13 ran on the same poses.
  EXPECT_NE(r.out.find("P' measured (eq. 10-11"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paper, eq. 12-13       ^G t_P"), std::string::npos) << r.out;
  // Every calibration pose is kept: 30 rows after the header; the residual per pose has the RMS the
  // command printed for the pivot fit.
  const std::string poses = read_text(out + "/poses.csv");
  EXPECT_EQ(std::count(poses.begin(), poses.end(), '\n'), 31) << poses;
  std::istringstream lines(poses);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "station,cycles,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,residual_mm");
  double sum_sq = 0;
  int n = 0;
  while (std::getline(lines, line)) {
    const double res = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_TRUE(res >= 0 && res < 1.0) << line;
    sum_sq += res * res, ++n;
  }
  ASSERT_EQ(n, 30);
  const auto at = r.out.find("pivot least squares");
  ASSERT_NE(at, std::string::npos) << r.out;
  const auto rms_at = r.out.find("residual RMS ", at);
  ASSERT_NE(rms_at, std::string::npos) << r.out;
  EXPECT_NEAR(std::sqrt(sum_sq / n), std::stod(r.out.substr(rms_at + 13)), 1e-4) << r.out;
  expect_loads_in_python(out + "/poses.csv", "station,cycles,x_mm", 30);
  expect_loads_in_python(out + "/states.csv", "t_s,cycle,n_sources,flags,x_mm", -1);
  const nlohmann::json err = nlohmann::json::parse(std::ifstream(out + "/calibration_error.json"));
  EXPECT_EQ(err["method"], "pivot");
  EXPECT_EQ(err["true_gTp_mm"].size(), 3u);
}

TEST(CalibrateTip, ThroughTheAlterProtocol) {
  const std::string out = temp("cal_alter");
  const Result r = calibrate(kSrc + "/configs/alter_calibrate_tip.yaml", out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(calibration_error_mm(out), 0.5) << r.out;
  EXPECT_NE(read_text(out + "/tob_tip.yaml").find("poses: 30"), std::string::npos);
}

TEST(CalibrateTip, PaperMethodWithTheMeasuredPoint) {
  const std::string out = temp("cal_paper");
  const std::string cfg = variant(out, {{"method: pivot", "method: paper"}, {"stations: 30", "stations: 12"},
                                        {"poses: 30", "poses: 12"}});
  const Result r = calibrate(cfg, out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(calibration_error_mm(out), 0.5) << r.out;
  EXPECT_NE(read_text(out + "/tob_tip.yaml").find("method: paper_eq10_13"), std::string::npos);
}

TEST(CalibrateTip, TooFewPausesIsAnErrorThatSaysWhatToDo) {
  const std::string out = temp("cal_few");
  const std::string cfg = variant(out, {{"stations: 30", "stations: 2"}});
  const Result r = calibrate(cfg, out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("only 2 distinct pauses"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("at least 3"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out + "/tob_tip.yaml"));
  EXPECT_TRUE(std::filesystem::exists(out + "/poses.csv"));  // what was measured is kept
}

TEST(CalibrateTip, PaperMethodWithoutAPointIsRefused) {
  const std::string out = temp("cal_nopoint");
  const std::string cfg = variant(out, {{"method: pivot", "method: paper"}, {"marker_s: 2.0", "marker_s: 0"},
                                        {"stations: 30", "stations: 4"}, {"poses: 30", "poses: 4"}});
  const Result r = calibrate(cfg, out);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("calibration.point_mm"), std::string::npos) << r.out;
}

TEST(CalibrateTip, BadCalibrationKeyIsNamed) {
  const std::string out = temp("cal_badkey");
  const std::string cfg = variant(out, {{"method: pivot", "method: guess"}});
  const Result r = calibrate(cfg, out);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("calibration.method"), std::string::npos) << r.out;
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
  // The record says tool_ and path_, never true_, and loads in pandas and numpy.
  const std::string header = read_text(out + "/replay.csv").substr(0, read_text(out + "/replay.csv").find('\n'));
  EXPECT_EQ(header.find("true_"), std::string::npos) << header;
  EXPECT_NE(header.find("tool_x_mm"), std::string::npos) << header;
  EXPECT_NE(header.find("path_x_mm"), std::string::npos) << header;
  expect_loads_in_python(out + "/replay.csv", "t_s,cycle,n_sources,flags,tool_x_mm", static_cast<long>(rows.size()));
  // Tool speed along the path within the replay limit (15 mm/s) plus feedback slack, every period,
  // and down to a stop at each of the three interior corners.
  EXPECT_NE(r.out.find("3 corner stops"), std::string::npos) << r.out;
  const double corner_x[] = {210, 200, 120}, corner_z[] = {448, 468, 468};
  double slowest_at_corner[] = {1e9, 1e9, 1e9};
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double v = tool_speed_mm_s(rows, k);
    ASSERT_LT(v, 15.5) << "period " << k;
    for (int c = 0; c < 3; ++c)
      if (std::hypot(rows[k].X_WG->x_mm - corner_x[c], rows[k].X_WG->z_mm - corner_z[c]) < 0.5)
        slowest_at_corner[c] = std::min(slowest_at_corner[c], v);
  }
  // A period containing the stop averages at most accel * period = 40 * 0.028 = 1.12 mm/s (15 without).
  for (int c = 0; c < 3; ++c) EXPECT_LT(slowest_at_corner[c], 1.2) << "corner " << c;
}

// A replay of the short trapezium through another robot link: every axis's MAE below the paper's Table 3
// and the tool never faster than the replay's 15 mm/s plus feedback slack.
void expect_beats_table3_at_15_mm_s(const std::string& replay_csv) {
  const auto rows = humanpt::report::read_records(replay_csv);
  ASSERT_GT(rows.size(), 100u);
  const auto table = humanpt::report::compute_errors(rows);
  const auto& paper = humanpt::report::paper_table("trapezium");
  for (std::size_t i = 0; i < 6; ++i) EXPECT_LT(table.mae[i], paper.mae[i]) << humanpt::report::kAxisNames[i];
  for (std::size_t k = 1; k < rows.size(); ++k) ASSERT_LT(tool_speed_mm_s(rows, k), 15.5) << "period " << k;
}

TEST(Replay, ShortTrapeziumThroughTheAlterProtocolBeatsTable3) {
  const std::string out = temp("replay_alter");
  write_trapezium(out + "/path.csv");
  const Result r = run("replay --quiet --config " + kSrc + "/configs/alter_replay.yaml " + out + "/path.csv --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  expect_beats_table3_at_15_mm_s(out + "/replay.csv");
}

// The two-machine split: the replay's robot behind `humanpt robot-server` (the simulator served on a
// loopback port), so the dry run asks the served arm's kinematics over the link (schema 2) before the arm
// moves, and the commands go through the server's limits and watchdog.
TEST(Replay, ShortTrapeziumThroughTheRobotServerBeatsTable3) {
  const std::string out = temp("replay_remote");
  write_trapezium(out + "/path.csv");
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(21000 + getpid() % 20000);
  std::string server = read_text(kSrc + "/configs/robot_server_sim.yaml");
  const std::string bind = "bind: tcp://127.0.0.1:5555";
  ASSERT_NE(server.find(bind), std::string::npos);
  server.replace(server.find(bind), bind.size(), "bind: " + endpoint);
  std::ofstream(out + "/server.yaml") << server;
  std::string replay = read_text(kSrc + "/configs/sim_replay.yaml");
  const std::string robot = "robot: sim_robot:puma762";
  ASSERT_NE(replay.find(robot), std::string::npos);
  replay.replace(replay.find(robot), robot.size(), "robot: remote_robot:remote");
  const std::size_t section = replay.find("\nrobot:\n");  // the served robot's section is the server's
  ASSERT_NE(section, std::string::npos);
  replay.erase(section + 1, replay.find("\n\n", section) - section);
  replay += "\nremote:\n  endpoint: " + endpoint + "\n  timeout_ms: 2000\n  slow_timeout_ms: 10000\n";
  std::ofstream(out + "/replay.yaml") << replay;

  humanpt::test::Process srv({kBin, "robot-server", "--config", out + "/server.yaml"}, out, "server");
  ASSERT_TRUE(srv.wait_until([&] { return read_text(out + "/server.err").find("serving") != std::string::npos ||
                                          read_text(out + "/server.out").find("serving") != std::string::npos; },
                             30))
      << read_text(out + "/server.err");
  const Result r = run("replay --quiet --config " + out + "/replay.yaml " + out + "/path.csv --out " + out);
  srv.signal(SIGINT);
  const auto ended = srv.wait(20);
  ASSERT_EQ(r.code, 0) << r.out;
  expect_beats_table3_at_15_mm_s(out + "/replay.csv");
  EXPECT_FALSE(ended.timed_out);
  const std::string log = ended.out + ended.err;
  EXPECT_NE(log.find("0 watchdog stops"), std::string::npos) << log;
  EXPECT_NE(log.find("0 refused"), std::string::npos) << log;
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
  EXPECT_NE(r.out.find("path.csv:3: column 'x_mm': expected a number in [-1000000, 1000000], got 'x'"), std::string::npos) << r.out;
}
