// AlterRobot <-> pty <-> alter_emulator <-> ODE: counters, faults and the circle experiment through it.
// The emulator runs with --time-scale 0 (as fast as the host answers) unless a test needs the real cycle.
#include <humanpt/test/config_variant.hpp>
#include "alter_robot.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using humanpt::FlangeTwist;
using humanpt::Pose;
using humanpt::RobotState;
using humanpt::RobotStatus;
using humanpt::Vec3;
using humanpt::alter::AlterParams;
using humanpt::alter::AlterRobot;

namespace {

const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";

std::string variant(const std::string& base, const std::function<void(YAML::Node&)>& edit) {
  return humanpt::test::config_variant(kConfigs + base, HUMANPT_PLUGIN_DIR, "humanpt_alter", edit);
}

// A robot on the emulator (the arm at SimRobot's default q0), with a 50 ms deadline and a 5-cycle dead link.
AlterParams params(const std::vector<std::string>& flags, double time_scale = 0) {
  AlterParams p;
  p.emulator = true;
  p.emulator_path = HUMANPT_EMULATOR;
  p.config_file = variant("alter_emulated_circle.yaml", [](YAML::Node&) {});
  p.emulator_args = {"--time-scale", std::to_string(time_scale)};
  p.emulator_args.insert(p.emulator_args.end(), flags.begin(), flags.end());
  p.report_timeout_ms = 50;
  p.dead_link_cycles = 5;
  return p;
}

Vec3 position(AlterRobot& r) {
  RobotState s;
  r.read(s);
  return s.wTf.translation();
}

// Drives `cycles` cycles of 10 mm/s along flange x; returns how many cycles ended in Fault.
int drive(AlterRobot& r, int cycles) {
  FlangeTwist fV;
  fV.v_mm_s = Vec3(10, 0, 0);
  int faults = 0;
  for (int k = 0; k < cycles; ++k) faults += r.command(fV) == RobotStatus::Fault;
  return faults;
}

}  // namespace

TEST(AlterLink, StartReadsThePoseAndMovesByTheCorrections) {
  AlterRobot r(params({}));
  ASSERT_EQ(r.start(), RobotStatus::Ok) << r.last_error();
  const Vec3 p0 = position(r);
  EXPECT_EQ(drive(r, 50), 0);
  const double moved_mm = (position(r) - p0).norm();
  EXPECT_NEAR(moved_mm, 10 * 50 * 0.028, 1.0);  // 14 mm, less the arm's acceleration ramp
  EXPECT_EQ(r.late_answers(), 0u);
  EXPECT_EQ(r.checksum_errors(), 0u);
}

TEST(AlterLink, HugeTwistMovesAtMostTheLimitPerCycle) {
  AlterRobot r(params({}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  FlangeTwist fV;
  fV.v_mm_s = Vec3(1e5, 2e5, 0);
  fV.w_rad_s = Vec3(0, 0, 100);
  RobotState s0, s1;
  for (int k = 0; k < 40; ++k) {
    r.read(s0);
    r.command(fV);
    r.read(s1);
    const Pose d = s0.wTf.inverse() * s1.wTf;
    ASSERT_LE(d.translation().norm(), 2.8 * 1.02) << "cycle " << k;  // the arm's own overshoot: 2%
    ASSERT_LE(humanpt::rad2deg(Eigen::AngleAxisd(d.linear()).angle()), 1.68 * 1.02) << "cycle " << k;
  }
}

TEST(AlterLink, LateAnswersAreCountedAndTheArmHolds) {
  // The real 28 ms cycle: a host that sleeps 70 ms misses the controller's deadline.
  AlterRobot r(params({}, 1.0));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  EXPECT_EQ(drive(r, 5), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(70));
  EXPECT_EQ(drive(r, 5), 0);
  EXPECT_GE(r.late_answers(), 1u);
  EXPECT_FALSE(r.faulted());
}

TEST(AlterLink, DeadLinkFaultsAndRefusesToMove) {
  AlterRobot r(params({"--unplug-at-cycle", "5", "--unplug-s", "2"}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  int survived = 0;
  FlangeTwist fV;
  fV.v_mm_s = Vec3(10, 0, 0);
  while (survived < 40 && r.command(fV) != RobotStatus::Fault) ++survived;
  // start() takes report 0, reports 1-4 are answered, then dead_link_cycles - 1 = 4 warnings.
  EXPECT_GE(survived, 4 + 4);
  EXPECT_LE(survived, 5 + 4);
  EXPECT_NE(r.last_error().find("dead link"), std::string::npos) << r.last_error();
  RobotState s;
  EXPECT_EQ(r.read(s), RobotStatus::Fault);
  const Vec3 p = s.wTf.translation();
  EXPECT_EQ(r.command(fV), RobotStatus::Fault);
  EXPECT_EQ(position(r), p);
  std::printf("dead link after %d cycles (4 answered), missed reports %llu\n", survived,
              static_cast<unsigned long long>(r.missed_reports()));
}

TEST(AlterLink, ClosedPtyFaultsNamingTheDevice) {
  AlterRobot r(params({"--close-at-cycle", "5"}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  int survived = 0;
  while (survived < 40 && drive(r, 1) == 0) ++survived;
  EXPECT_LE(survived, 6);
  EXPECT_NE(r.last_error().find("/dev/pts/"), std::string::npos) << r.last_error();
}

TEST(AlterLink, ShortUnplugRecovers) {
  AlterRobot r(params({"--unplug-at-cycle", "10", "--unplug-s", "0.15"}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  EXPECT_EQ(drive(r, 40), 0);
  EXPECT_GE(r.missed_reports(), 1u);
  EXPECT_FALSE(r.faulted());
}

struct ByteFault {
  const char* flag;
  bool checksum;  // shows up as a checksum error (else as a resync only)
};

// Readable test names in ctest instead of the struct's bytes.
void PrintTo(const ByteFault& f, std::ostream* os) { *os << f.flag; }

class AlterByteFaults : public ::testing::TestWithParam<ByteFault> {};

TEST_P(AlterByteFaults, AreCountedAndTheLinkCarriesOn) {
  AlterRobot r(params({GetParam().flag, "7"}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  const Vec3 p0 = position(r);
  EXPECT_EQ(drive(r, 70), 0);
  EXPECT_FALSE(r.faulted());
  EXPECT_GE(r.resyncs(), 5u);
  if (GetParam().checksum) EXPECT_GE(r.checksum_errors(), 5u);
  EXPECT_GE(r.late_answers(), 5u);  // each lost report: the controller applied a zero correction
  EXPECT_GT((position(r) - p0).norm(), 10 * 0.028 * 40);  // still moving on most cycles
}

INSTANTIATE_TEST_SUITE_P(Faults, AlterByteFaults,
                         ::testing::Values(ByteFault{"--drop-byte-every", true}, ByteFault{"--corrupt-byte-every", true},
                                           ByteFault{"--bad-checksum-every", true}));

TEST(AlterLink, LateReportsAreMissedNotFatal) {
  AlterRobot r(params({"--late-every", "10", "--late-ms", "80"}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  EXPECT_EQ(drive(r, 50), 0);
  EXPECT_GE(r.missed_reports(), 4u);
  EXPECT_FALSE(r.faulted());
}

class AlterModes : public ::testing::TestWithParam<std::pair<bool, bool>> {};  // world frame, cumulative

TEST_P(AlterModes, MoveTheFlangeAlongItsOwnX) {
  AlterParams p = params({});
  p.world_frame = GetParam().first, p.cumulative = GetParam().second;
  AlterRobot r(p);
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  RobotState s0, s1;
  r.read(s0);
  EXPECT_EQ(drive(r, 50), 0);
  r.read(s1);
  // The displacement seen in the start flange frame: along +x, 14 mm less the acceleration ramp.
  const Vec3 d_f = s0.wTf.linear().transpose() * (s1.wTf.translation() - s0.wTf.translation());
  EXPECT_NEAR(d_f.x(), 14.0, 1.0);
  EXPECT_NEAR(d_f.y(), 0.0, 0.1);
  EXPECT_NEAR(d_f.z(), 0.0, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Modes, AlterModes,
                         ::testing::Values(std::make_pair(false, false), std::make_pair(true, false),
                                           std::make_pair(false, true), std::make_pair(true, true)));

namespace {

struct Sample {
  double t_s, stamp_s;
  bool stale;
  RobotStatus status;
};

// Only reads (no command: the server's watchdog holding the arm), every 10 ms for `seconds`.
std::vector<Sample> read_only(AlterRobot& r, double seconds) {
  std::vector<Sample> out;
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t > seconds) break;
    RobotState s;
    const RobotStatus st = r.read(s);
    out.push_back({t, s.stamp_s, (s.flags & humanpt::kStaleState) != 0, st});
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return out;
}

std::map<std::string, double> read_stats(const std::string& file) {
  std::map<std::string, double> m;
  std::ifstream in(file);
  std::string key;
  double v;
  while (in >> key >> v) m[key] = v;
  return m;
}

}  // namespace

TEST(AlterLink, ReadTakesTheReportsWhileNoCommandArrives) {
  // The real 28 ms cycle; the host holds the arm and only reads, as robot-server does under its watchdog.
  AlterRobot r(params({}, 1.0));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  EXPECT_EQ(drive(r, 5), 0);
  r.stop();
  const auto samples = read_only(r, 0.6);
  const double advanced_s = samples.back().stamp_s - samples.front().stamp_s;
  int stale = 0;
  for (const auto& s : samples) stale += s.stale;
  std::printf("read-only for 0.6 s: stamp advanced %.3f s over %zu reads, %d flagged stale\n", advanced_s,
              samples.size(), stale);
  EXPECT_GE(advanced_s, 0.6 * 0.6);   // the controller's clock, not frozen at the last command
  EXPECT_LE(advanced_s, 0.6 + 0.06);
  EXPECT_LE(stale, static_cast<int>(samples.size()) / 4);  // a report every period: fresh but for late ones
  EXPECT_FALSE(r.faulted());
}

TEST(AlterLink, ReadsSayWhenThePoseIsStale) {
  // The line goes silent for 0.5 s: every read in it past one period is flagged and Warning, its stamp
  // frozen; afterwards the reads are fresh again.
  AlterRobot r(params({"--unplug-at-cycle", "10", "--unplug-s", "0.5"}, 1.0));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  EXPECT_EQ(drive(r, 8), 0);
  const auto samples = read_only(r, 1.2);
  // The longest run of consecutive stale reads: the silence.
  std::size_t best_begin = 0, best_end = 0;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    while (j < samples.size() && samples[j].stale) ++j;
    if (j - i > best_end - best_begin) best_begin = i, best_end = j;
    i = j + 1;
  }
  int stale = 0, stale_ok = 0, fresh_after = 0;
  for (const auto& s : samples) stale += s.stale, stale_ok += s.stale && s.status == RobotStatus::Ok;
  bool frozen = best_end > best_begin;
  for (std::size_t i = best_begin; i < best_end; ++i) frozen = frozen && samples[i].stamp_s == samples[best_begin].stamp_s;
  for (std::size_t i = best_end; i < samples.size(); ++i) fresh_after += !samples[i].stale && samples[i].status == RobotStatus::Ok;
  const double run_s = best_end > best_begin ? samples[best_end - 1].t_s - samples[best_begin].t_s : 0;
  std::printf("silent line: %d of %zu reads stale, the longest run %zu reads over %.3f s, %d fresh after it\n", stale,
              samples.size(), best_end - best_begin, run_s, fresh_after);
  EXPECT_GE(run_s, 0.4);                 // 0.5 s less one period
  EXPECT_LE(run_s, 0.5 + 0.1);
  EXPECT_EQ(stale_ok, 0);                // each stale read is a Warning
  EXPECT_TRUE(frozen);                   // and says the same stamp: nothing new arrived
  EXPECT_GE(fresh_after, 10);
}

TEST(AlterLink, AReportIsFreshWhenFirstReadThenStaleAfterAPeriod) {
  // --time-scale 0: the controller waits (500 ms) for the answer to its report.
  AlterRobot r(params({}));
  ASSERT_EQ(r.start(), RobotStatus::Ok);
  RobotState a, b, c;
  EXPECT_EQ(r.read(a), RobotStatus::Ok);
  EXPECT_FALSE(a.flags & humanpt::kStaleState);
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  EXPECT_EQ(r.read(b), RobotStatus::Warning);
  EXPECT_TRUE(b.flags & humanpt::kStaleState);
  EXPECT_EQ(b.stamp_s, a.stamp_s);
  ASSERT_EQ(drive(r, 1), 0);  // answered: the next report comes at once
  EXPECT_EQ(r.read(c), RobotStatus::Ok);
  EXPECT_FALSE(c.flags & humanpt::kStaleState);
  EXPECT_NEAR(c.stamp_s - a.stamp_s, 0.028, 1e-12);
}

TEST(AlterLink, DestroyingAStartedRobotBringsTheArmToRest) {
  const std::string stats = (fs::temp_directory_path() / ("humanpt_alter_stats_" + std::to_string(getpid()))).string();
  {
    AlterRobot r(params({"--stats-file", stats}));
    ASSERT_EQ(r.start(), RobotStatus::Ok);
    EXPECT_EQ(drive(r, 30), 0);  // 10 mm/s
  }  // no stop() called: the destructor must hold the arm before closing the line
  const auto m = read_stats(stats);
  std::remove(stats.c_str());
  ASSERT_TRUE(m.count("last_speed_mm_s")) << "no stats from the emulator in " << stats;
  std::printf("emulated arm: peak %.3f mm/s while driven, %.6f mm/s %.6f deg/s over its last cycle\n",
              m.at("max_speed_mm_s"), m.at("last_speed_mm_s"), m.at("last_speed_deg_s"));
  EXPECT_GE(m.at("max_speed_mm_s"), 8.0);  // it was moving: the measure sees motion
  EXPECT_LT(m.at("last_speed_mm_s"), 1e-3);
  EXPECT_LT(m.at("last_speed_deg_s"), 1e-3);
  EXPECT_GE(m.at("answers"), 31);          // 30 commands and the hold
}
