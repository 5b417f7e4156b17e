// humanpt calibrate-cell and check-cell as processes on the simulator: the files, the exit codes (0
// calibrated / no drift, 1 drift, 2 bad arguments, 3 degenerate stations, 130 on SIGINT), and that a run
// config can use what calibrate-cell wrote.
#include <humanpt/config.hpp>
#include <humanpt/psvs/psvs_model.hpp>
#include <humanpt/session/params.hpp>
#include <humanpt/test/process.hpp>
#include <humanpt/tob_layout.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using humanpt::test::read_text;
using humanpt::test::run_process;

namespace {

const std::string kBin = std::string(HUMANPT_BIN_DIR) + "/humanpt";

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_cellcmd_" + name);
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
