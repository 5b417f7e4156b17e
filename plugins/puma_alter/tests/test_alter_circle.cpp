// The circle experiment through ALTER (puma_alter <-> pty <-> alter_emulator <-> ODE) against the direct
// simulator (configs/sim_circle.yaml), and over each injected fault. Prints the numbers of docs/alter.md.
#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/session_run.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>

namespace fs = std::filesystem;
using humanpt::SessionSummary;
using humanpt::EndReason;

namespace {

const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";

std::string variant(const std::string& base, const std::function<void(YAML::Node&)>& edit) {
  return humanpt::test::config_variant(kConfigs + base, HUMANPT_PLUGIN_DIR, "humanpt_alter_circle", edit);
}

SessionSummary run(const std::string& config) {
  return humanpt::test::run_session(config, fs::path(config).replace_extension("").string() + "_out");
}

std::string alter_circle(const std::vector<std::string>& flags) {
  return variant("alter_emulated_circle.yaml", [&](YAML::Node& c) {
    c["robot"]["alter"]["emulator_path"] = HUMANPT_EMULATOR;
    c["robot"]["alter"]["report_timeout_ms"] = 50;  // short, so that each fault costs little wall time
    for (const auto& f : flags) c["robot"]["alter"]["emulator_args"].push_back(f);
  });
}

void print_table(const char* name, const SessionSummary& s) {
  std::printf("%-10s MAE", name);
  for (double v : s.score.table->mae) std::printf(" %.4f", v);
  std::printf("  MaxE");
  for (double v : s.score.table->max_e) std::printf(" %.4f", v);
  std::printf("  samples %llu cycles %llu\n", static_cast<unsigned long long>(s.samples),
              static_cast<unsigned long long>(s.cycles));
}

const SessionSummary& direct() {
  static const SessionSummary s = run(variant("sim_circle.yaml", [](YAML::Node&) {}));
  return s;
}

}  // namespace

TEST(AlterCircle, SameTableAsTheDirectSimulator) {
  const SessionSummary& d = direct();
  const SessionSummary a = run(alter_circle({}));
  print_table("direct", d);
  print_table("alter", a);
  ASSERT_TRUE(a.score.table.has_value() && d.score.table.has_value());
  EXPECT_EQ(a.samples, d.samples);
  EXPECT_EQ(a.tracking.lost_cycles, 0u);
  for (std::size_t k = 0; k < 6; ++k) {
    // Per axis: within 2x of the direct run or 0.01 mm / deg of it, whichever is looser.
    const double bound = std::max(2 * d.score.table->mae[k], d.score.table->mae[k] + 0.01);
    EXPECT_LE(a.score.table->mae[k], bound) << "axis " << k;
  }
  EXPECT_EQ(a.limit_violations, 0u);
  EXPECT_LE(a.max_flange_linear_mm_s, 100 * 1.02);
}

struct CircleFault {
  const char* name;
  std::vector<std::string> flags;
};

// Readable test names in ctest instead of the struct's bytes.
void PrintTo(const CircleFault& f, std::ostream* os) { *os << f.name; }

class AlterCircleFaults : public ::testing::TestWithParam<CircleFault> {};

TEST_P(AlterCircleFaults, KeepsTrackingWithinTheLimitsAndLosesNoSample) {
  const SessionSummary& d = direct();
  const SessionSummary a = run(alter_circle(GetParam().flags));
  std::printf("fault %-14s cycles %llu (direct %llu)  samples %llu (direct %llu)  max cmd %.1f mm/s %.1f deg/s  "
              "max flange %.1f mm/s %.1f deg/s  lost %llu  path dev max %.4f mm\n",
              GetParam().name, static_cast<unsigned long long>(a.cycles), static_cast<unsigned long long>(d.cycles),
              static_cast<unsigned long long>(a.samples), static_cast<unsigned long long>(d.samples),
              a.max_cmd_linear_mm_s, a.max_cmd_angular_deg_s, a.max_flange_linear_mm_s, a.max_flange_angular_deg_s,
              static_cast<unsigned long long>(a.tracking.lost_cycles), a.score.deviation ? a.score.deviation->max_mm : -1.0);
  EXPECT_EQ(a.samples, d.samples);  // samples lost: 0
  EXPECT_EQ(a.tracking.lost_cycles, 0u);
  EXPECT_EQ(a.limit_violations, 0u);
  EXPECT_LE(a.max_flange_linear_mm_s, 100 * 1.02);
  EXPECT_LE(a.max_flange_angular_deg_s, 60 * 1.02);
  ASSERT_TRUE(a.score.deviation);
  EXPECT_LT(a.score.deviation->max_mm, 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, AlterCircleFaults,
    ::testing::Values(CircleFault{"drop_byte", {"--drop-byte-every", "50"}},
                      CircleFault{"corrupt_byte", {"--corrupt-byte-every", "50"}},
                      CircleFault{"bad_checksum", {"--bad-checksum-every", "50"}},
                      CircleFault{"late_report", {"--late-every", "100", "--late-ms", "80"}},
                      CircleFault{"unplug_0.2s", {"--unplug-at-cycle", "300", "--unplug-s", "0.2"}}),
    [](const auto& info) { return std::string(info.param.name).substr(0, std::string(info.param.name).find('.')); });

TEST(AlterCircle, LongUnplugStopsTheRunWithADeadLink) {
  // A fault of the robot ends the run with the reason recorded, the robot stopped, exit code 3.
  const SessionSummary s = run(alter_circle({"--unplug-at-cycle", "300", "--unplug-s", "2"}));
  EXPECT_EQ(s.end, EndReason::RobotFault);
  EXPECT_NE(s.end_detail.find("dead link"), std::string::npos) << s.end_detail;
  EXPECT_TRUE(s.robot_stopped);
  EXPECT_EQ(s.exit_code, 3);
  EXPECT_GT(s.samples, 20u);  // what was recorded before the fault is kept
}

TEST(AlterCircle, ClosedPtyStopsTheRun) {
  const SessionSummary s = run(alter_circle({"--close-at-cycle", "300"}));
  EXPECT_EQ(s.end, EndReason::RobotFault);
  EXPECT_NE(s.end_detail.find("line closed"), std::string::npos) << s.end_detail;
  EXPECT_TRUE(s.robot_stopped);
  EXPECT_EQ(s.exit_code, 3);
}
