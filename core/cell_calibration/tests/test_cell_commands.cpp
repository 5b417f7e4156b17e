// humanpt calibrate-cell and check-cell as processes on the simulator: the files, the exit codes (0
// calibrated / no drift, 1 drift, 2 bad arguments, 3 degenerate stations, 130 on SIGINT), and that a run
// config can use what calibrate-cell wrote.
#include <humanpt/config.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/session/params.hpp>
#include <humanpt/test/process.hpp>
#include <humanpt/tob_layout.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using humanpt::test::read_text;
using humanpt::test::run_process;

namespace {

const std::string kBin = std::string(HUMANPT_BIN_DIR) + "/humanpt";

// Per-process folders (several checkouts run their tests on one machine), removed when the tests end.
struct Cleanup {
  std::vector<fs::path> dirs;
  ~Cleanup() {
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
};
Cleanup g_cleanup;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_cellcmd_" + name + "_" + std::to_string(::getpid()));
  g_cleanup.dirs.push_back(d);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// configs/sim_calibrate_cell.yaml with `from` replaced by `to` (each must occur).
fs::path config_variant(const fs::path& dir, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = read_text(std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_cell.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path file = dir / "config.yaml";
  std::ofstream(file) << text;
  return file;
}

const std::string kTruthMount = "fTc: [1.5, -2.0, 121.2, 0.35, -0.4, 0.25]";

// One calibration shared by the tests (it takes a few seconds).
const fs::path& calibrated() {
  static const fs::path out = [] {
    const fs::path dir = fresh_dir("calibrated");
    const auto e = run_process({kBin, "calibrate-cell", "--config", config_variant(dir, {}).string(), "--out",
                                (dir / "cal").string(), "--quiet"},
                               dir, 240);
    EXPECT_EQ(e.exit_code, 0) << e.out << e.err;
    return dir / "cal";
  }();
  return out;
}

TEST(CalibrateCellCommand, WritesTheCellThatARunConfigCanUse) {
  const fs::path& cal = calibrated();
  for (const char* f : {"cell.yaml", "reference.yaml", "report.txt", "stations.png", "residuals.png"})
    EXPECT_TRUE(fs::exists(cal / f)) << f;
  const std::string report = read_text(cal / "report.txt");
  EXPECT_NE(report.find("robot stopped: yes"), std::string::npos);
  EXPECT_NE(report.find("15 complete"), std::string::npos) << report;
  // A run config taking the PSVS from cell.yaml, and its cell and tob sections as they are.
  const humanpt::Config run = humanpt::Config::from_string(
      "psvs: {from: " + (cal / "cell.yaml").string() + "}\n", (cal / "run.yaml").string());
  const humanpt::PsvsParams p = humanpt::PsvsParams::from_config(run.section("psvs"));
  EXPECT_NEAR(p.b_mm, 100.3, 0.1);  // the simulated truth, within the 0.1 % target
  const humanpt::Config cell = humanpt::Config::load((cal / "cell.yaml").string());
  const humanpt::Pose fTc = humanpt::CellParams::from_config(cell).fTc;
  EXPECT_NEAR(fTc.translation().x(), 1.5, 0.05);
  EXPECT_NEAR(fTc.translation().z(), 121.2, 0.3);
  const humanpt::TobLayout tob = humanpt::TobLayout::from_config(cell.section("tob"));
  const auto sides = tob.side_lengths_mm();
  EXPECT_NEAR(sides[0], 20.0893, 0.01);  // |BC| of the as-built truth (C - B = (20.09, -0.08))
}

TEST(CalibrateCellCommand, CrossCheckAgreesWithAConfigThatIsRight) {
  // The simulated cell exactly as its config says (no truth section): the cross-check of the calibrated
  // values against the config's finds no parameter more than 3 SD away; the as-built cell had all 13.
  const fs::path dir = fresh_dir("exact");
  std::string text = read_text(std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_cell.yaml");
  text = text.substr(0, text.find("  truth:"));
  const fs::path file = dir / "config.yaml";
  std::ofstream(file) << text;
  const auto e = run_process({kBin, "calibrate-cell", "--config", file.string(), "--out", (dir / "cal").string(), "--quiet"},
                             dir, 240);
  ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
  const std::string report = read_text(dir / "cal" / "report.txt");
  EXPECT_NE(report.find("0 of 13 differ by more than 3 SD: the config agrees"), std::string::npos) << report;
  EXPECT_NE(read_text(calibrated() / "report.txt").find("13 of 13 differ by more than 3 SD"), std::string::npos);
}

// The board-based PSVS of the same simulated rig (cell_calibration.truth.psvs): board pairs rendered through
// it, calibrate-psvs on them, its psvs.yaml (with psvs_sd) in DIR. Shared: it takes a few seconds.
const fs::path& board_psvs() {
  static const fs::path out = [] {
    const fs::path dir = fresh_dir("board_psvs");
    std::ofstream(dir / "rig.yaml") << "psvs: {image_width: 1280, image_height: 1024, au: 1403.5, av: 1398.0, u0R: 634.9, v0R: 510.3,\n"
                                       "       u0L: 647.2, v0L: 512.6, b: 100.3, mirror_thickness: 1.0, refraction_index: 1.5, omega1_deg: 45.0}\n"
                                       "tob: {sources: {A: [10, 0, 0], B: [0, 30, 0], C: [20, 30, 0]}, source_diameter: 3.5}\n";
    const std::string board[] = {"--board", "squares", "--cols", "7", "--rows", "5", "--square-mm", "20", "--pitch-mm", "30"};
    std::vector<std::string> render = {std::string(HUMANPT_BIN_DIR) + "/psvs_render", "--config", (dir / "rig.yaml").string(),
                                       "--out", (dir / "boards").string(), "--count", "16"};
    render.insert(render.end(), std::begin(board), std::end(board));
    const auto r = run_process(render, dir, 240);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    std::vector<std::string> cal = {kBin, "calibrate-psvs", "--out", (dir / "psvs").string(), "--right"};
    for (int i = 0; i < 16; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "right_%03d.png", i);
      cal.push_back((dir / "boards" / name).string());
    }
    cal.push_back("--left");
    for (int i = 0; i < 16; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "left_%03d.png", i);
      cal.push_back((dir / "boards" / name).string());
    }
    cal.insert(cal.end(), std::begin(board), std::end(board));
    const auto c = run_process(cal, dir, 240);
    EXPECT_EQ(c.exit_code, 0) << c.out << c.err;
    return dir / "psvs";
  }();
  return out;
}

// configs/sim_calibrate_cell.yaml with its psvs section replaced by `psvs: {from: FILE}` (and its cell
// section by `cell: {from: CELL}` when CELL is given).
fs::path config_with_psvs_from(const fs::path& dir, const fs::path& psvs_yaml, const fs::path& cell_yaml = {}) {
  std::string text = read_text(std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_cell.yaml");
  const auto a = text.find("\npsvs:\n"), b = text.find("\ntob:\n");
  EXPECT_TRUE(a != std::string::npos && b != std::string::npos && a < b);
  text.replace(a + 1, b - a, "psvs: {from: " + psvs_yaml.string() + "}\n");
  if (!cell_yaml.empty()) {
    const auto c = text.find("\ncell:\n"), e = text.find("\nservo:\n");
    EXPECT_TRUE(c != std::string::npos && e != std::string::npos && c < e);
    text.replace(c + 1, e - c, "cell: {from: " + cell_yaml.string() + "}\n");
  }
  const fs::path file = dir / "config.yaml";
  std::ofstream(file) << text;
  return file;
}

// A number in the report's cross-check row for `name` ("b (mm)"): the difference's size in SDs.
double cross_check_sd(const std::string& report, const std::string& name) {
  const auto at = report.find("Cross-check against");
  const auto row = report.find("\n  " + name + " ", at);
  if (at == std::string::npos || row == std::string::npos) return NAN;
  double diff = 0, z = 0;
  char unit[8] = {0};
  const std::string rest = report.substr(row + 3 + name.size());
  if (std::sscanf(rest.c_str(), "%lf %7s %lf", &diff, unit, &z) == 3) return z;
  if (std::sscanf(rest.c_str(), "%lf %lf", &diff, &z) == 2) return z;
  return NAN;
}

// calibrate-cell against the board-based PSVS of the same rig: the two calibrations agree within both their
// SDs on every PSVS parameter; a psvs.yaml whose baseline is 0.5 mm off is flagged on that row alone.
TEST(CalibrateCellCommand, CrossCheckAgainstABoardCalibrationWeighsBothUncertainties) {
  const fs::path& psvs = board_psvs();
  ASSERT_TRUE(fs::exists(psvs / "psvs.yaml"));
  const humanpt::Config board = humanpt::Config::load((psvs / "psvs.yaml").string());
  ASSERT_TRUE(board.section("psvs_sd").defined()) << read_text(psvs / "psvs.yaml");
  const double b_board = board.section("psvs").require<double>("b"), b_sd = board.section("psvs_sd").require<double>("b");
  std::printf("board-based: b %.4f mm (SD %.4f; the rig's 100.3)\n", b_board, b_sd);
  std::fflush(stdout);  // not again from the forked commands' copies of the buffer
  {
    const fs::path dir = fresh_dir("cross_board");
    const auto e = run_process({kBin, "calibrate-cell", "--config", config_with_psvs_from(dir, psvs / "psvs.yaml").string(), "--out",
                                (dir / "cal").string(), "--quiet"},
                               dir, 240);
    ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
    const std::string report = read_text(dir / "cal" / "report.txt");
    EXPECT_NE(report.find("psvs_sd"), std::string::npos) << report;
    for (const char* row : {"au (px)", "av (px)", "u0R (px)", "v0R (px)", "u0L (px)", "v0L (px)", "b (mm)"}) {
      const double z = cross_check_sd(report, row);
      std::printf("  %-8s %+6.2f SD of both\n", row, z), std::fflush(stdout);
      EXPECT_LT(std::abs(z), 3.0) << row << "\n" << report;
    }
  }
  {
    // The same file with b moved by 0.5 mm (far more than either calibration's SD) and its SDs kept.
    const fs::path dir = fresh_dir("cross_board_off");
    std::string text = read_text(psvs / "psvs.yaml");
    const auto at = text.find("\n  b: ");
    ASSERT_NE(at, std::string::npos);
    const auto end = text.find('\n', at + 1);
    char line[64];
    std::snprintf(line, sizeof line, "\n  b: %.10g", b_board + 0.5);
    text.replace(at, end - at, line);
    std::ofstream(dir / "psvs.yaml") << text;
    const auto e = run_process({kBin, "calibrate-cell", "--config", config_with_psvs_from(dir, dir / "psvs.yaml").string(), "--out",
                                (dir / "cal").string(), "--quiet"},
                               dir, 240);
    ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
    const std::string report = read_text(dir / "cal" / "report.txt");
    EXPECT_GT(std::abs(cross_check_sd(report, "b (mm)")), 3.0) << report;
    EXPECT_LT(std::abs(cross_check_sd(report, "au (px)")), 3.0) << report;
  }
  {
    // A psvs_sd that is not a positive number is refused before anything moves, naming the file and the key.
    const fs::path dir = fresh_dir("cross_board_bad");
    std::string text = read_text(psvs / "psvs.yaml");
    const auto at = text.find("psvs_sd:");
    ASSERT_NE(at, std::string::npos);
    const auto u = text.find("  u0L: ", at);
    const auto end = text.find('\n', u);
    text.replace(u, end - u, "  u0L: -0.2");
    std::ofstream(dir / "psvs.yaml") << text;
    const auto e = run_process({kBin, "calibrate-cell", "--config", config_with_psvs_from(dir, dir / "psvs.yaml").string(), "--out",
                                (dir / "cal").string(), "--quiet"},
                               dir, 240);
    EXPECT_EQ(e.exit_code, 2) << e.out << e.err;
    EXPECT_NE(e.err.find((dir / "psvs.yaml").string()), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("psvs_sd.u0L"), std::string::npos) << e.err;
    EXPECT_FALSE(fs::exists(dir / "cal" / "report.txt"));
  }
}

// The whole chain a field user runs: the PSVS from boards (calibrate-psvs), then the mount live from the TOB
// (calibrate-handeye --config, with that PSVS), then the cell from the TOB and the robot (calibrate-cell) with
// both taken by `from`: every one of the 13 rows agrees within both calibrations' SDs.
TEST(CalibrateCellCommand, CrossCheckAgainstTheHandEyeAndTheBoardsWeighsEveryRowByBoth) {
  const fs::path& psvs = board_psvs();
  const fs::path dir = fresh_dir("cross_chain");
  const auto h = run_process({kBin, "calibrate-handeye", "--config", config_with_psvs_from(dir, psvs / "psvs.yaml").string(), "--out",
                              (dir / "handeye").string()},
                             dir, 240);
  ASSERT_EQ(h.exit_code, 0) << h.out << h.err;
  const humanpt::Config he = humanpt::Config::load((dir / "handeye" / "hand_eye.yaml").string());
  ASSERT_TRUE(he.section("cell_sd").defined());
  // The run config takes the mount by `from` as it takes the PSVS.
  const fs::path cfg = config_with_psvs_from(dir, psvs / "psvs.yaml", dir / "handeye" / "hand_eye.yaml");
  const humanpt::Pose fTc = humanpt::CellParams::from_config(humanpt::Config::load(cfg.string())).fTc;
  const humanpt::Pose fTc_file = humanpt::CellParams::from_config(he).fTc;
  EXPECT_LT((fTc.translation() - fTc_file.translation()).norm(), 1e-9);
  const auto e = run_process({kBin, "calibrate-cell", "--config", cfg.string(), "--out", (dir / "cal").string(), "--quiet"}, dir, 240);
  ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
  const std::string report = read_text(dir / "cal" / "report.txt");
  EXPECT_NE(report.find("cell_sd"), std::string::npos) << report;
  for (const char* row : {"fTc tx", "fTc ty", "fTc tz", "fTc rot x", "fTc rot y", "fTc rot z"}) {
    const double z = cross_check_sd(report, row);
    std::printf("  %-9s %+6.2f SD of both\n", row, z), std::fflush(stdout);
    EXPECT_LT(std::abs(z), 3.0) << row << "\n" << report;
  }
  EXPECT_NE(report.find("0 of 13 differ by more than 3 SD"), std::string::npos) << report;
}

TEST(CellCommands, ACellFromAFileIsReadAndItsMistakesNamed) {
  const fs::path dir = fresh_dir("cell_from");
  std::ofstream(dir / "hand_eye.yaml") << "cell:\n  fTc: [1, 2, 3, 0, 0, 90]\ncell_sd:\n  fTc_flange: [0.1, 0.1, 0.1, 0.01, 0.01, 0.01]\n";
  std::ofstream(dir / "run.yaml") << "cell: {from: hand_eye.yaml}\n";  // relative to the run config's folder
  const humanpt::Pose p = humanpt::CellParams::from_config(humanpt::Config::load((dir / "run.yaml").string())).fTc;
  EXPECT_NEAR(p.translation().z(), 3.0, 1e-12);
  auto refused = [&](const std::string& run, const std::string& file_text, const std::string& says) {
    std::ofstream(dir / "other.yaml") << file_text;
    std::ofstream(dir / "bad.yaml") << run;
    try {
      humanpt::CellParams::from_config(humanpt::Config::load((dir / "bad.yaml").string()));
      ADD_FAILURE() << "accepted: " << run << " / " << file_text;
    } catch (const humanpt::ConfigError& x) {
      EXPECT_NE(std::string(x.what()).find(says), std::string::npos) << x.what();
    }
  };
  refused("cell: {from: hand_eye.yaml, fTc: [0, 0, 0, 0, 0, 0]}\n", "", "fTc");
  refused("cell: {from: missing.yaml}\n", "", "missing.yaml");
  refused("cell: {from: other.yaml}\n", "psvs: {b: 1}\n", "no cell section");
  refused("cell: {from: other.yaml}\n", "cell: {from: hand_eye.yaml}\n", "another from");
  // cell_sd is read by calibrate-cell before anything moves: not 6 positive numbers is named with file and key.
  const fs::path cfg = dir / "sim.yaml";
  {
    std::string text = read_text(std::string(HUMANPT_SOURCE_DIR) + "/configs/sim_calibrate_cell.yaml");
    const auto c = text.find("\ncell:\n"), e = text.find("\nservo:\n");
    text.replace(c + 1, e - c, "cell: {from: bad_sd.yaml}\n");
    std::ofstream(cfg) << text;
  }
  std::ofstream(dir / "bad_sd.yaml") << "cell:\n  fTc: [0, 0, 120, 0, 0, 0]\ncell_sd:\n  fTc_flange: [0.1, 0.1, 0.1, 0.01, 0.01]\n";
  const auto r = run_process({kBin, "calibrate-cell", "--config", cfg.string(), "--out", (dir / "cal").string(), "--quiet"}, dir, 60);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("bad_sd.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cell_sd.fTc_flange"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("expected 6 SDs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "cal" / "report.txt"));
}

TEST(CheckCellCommand, PassesTheSameCellAndFlagsAMovedMount) {
  const fs::path& cal = calibrated();
  {
    const fs::path dir = fresh_dir("check_same");
    const auto e = run_process({kBin, "check-cell", "--config", config_variant(dir, {}).string(), "--against", cal.string()}, dir);
    EXPECT_EQ(e.exit_code, 0) << e.out << e.err;
    EXPECT_NE(e.out.find("no drift"), std::string::npos) << e.out;
  }
  {
    const fs::path dir = fresh_dir("check_moved");
    const auto e = run_process({kBin, "check-cell", "--config",
                                config_variant(dir, {{kTruthMount, "fTc: [1.5, -1.5, 121.2, 0.35, -0.4, 0.25]"}}).string(),
                                "--against", cal.string(), "--quiet"},
                               dir);
    EXPECT_EQ(e.exit_code, 1) << e.out << e.err;
    EXPECT_NE(e.out.find("DRIFT"), std::string::npos) << e.out;
  }
}

TEST(CellCommands, DegenerateStationsAreRefusedWithTheReason) {
  // No tilt and no spin: every station looks along the same direction; only the depth and aim change.
  const fs::path dir = fresh_dir("degenerate");
  const auto e = run_process({kBin, "calibrate-cell", "--config",
                              config_variant(dir, {{"tilt_deg: 20", "tilt_deg: 0"}, {"spin_deg: 25", "spin_deg: 0"}}).string(),
                              "--out", (dir / "cal").string(), "--quiet", "--stations", "6"},
                             dir);
  EXPECT_EQ(e.exit_code, 3) << e.out << e.err;
  EXPECT_NE(e.err.find("no two stations differ"), std::string::npos) << e.err;
  EXPECT_TRUE(fs::exists(dir / "cal" / "report.txt"));
  EXPECT_FALSE(fs::exists(dir / "cal" / "cell.yaml")) << "no calibration is written for a refused set";
}

TEST(CellCommands, BadArgumentsAndConfigsAreExit2NamingTheProblem) {
  const fs::path dir = fresh_dir("bad");
  auto e = run_process({kBin, "calibrate-cell", "--config", config_variant(dir, {}).string(), "--out",
                        (dir / "o").string(), "--stations", "2"},
                       dir);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("--stations"), std::string::npos) << e.err;
  e = run_process({kBin, "calibrate-cell", "--config", config_variant(dir, {{"settle_s: 0.3", "setle_s: 0.3"}}).string(),
                   "--out", (dir / "o").string()},
                  dir);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("setle_s"), std::string::npos) << e.err;
  e = run_process({kBin, "check-cell", "--config", config_variant(dir, {}).string(), "--against", (dir / "nothing").string()}, dir);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("reference.yaml: no such file"), std::string::npos) << e.err;
}

TEST(CellCommands, SigintStopsTheRobotAndSaysSo) {
  const fs::path dir = fresh_dir("sigint");
  humanpt::test::Process p({kBin, "calibrate-cell", "--config", config_variant(dir, {}).string(), "--out",
                            (dir / "cal").string()},
                           dir);
  ASSERT_TRUE(p.wait_until([&] { return read_text(dir / "proc.out").find("station  2") != std::string::npos; }, 120));
  p.signal(SIGINT);
  const auto e = p.wait(60);
  EXPECT_EQ(e.exit_code, 128 + SIGINT) << e.out << e.err;
  const std::string report = read_text(dir / "cal" / "report.txt");
  EXPECT_NE(report.find("interrupted by SIGINT"), std::string::npos) << report;
  EXPECT_NE(report.find("robot stopped: yes"), std::string::npos) << report;
}

}  // namespace
