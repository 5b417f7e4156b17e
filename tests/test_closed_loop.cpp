// The closed loop in simulation, as `humanpt run` drives it: ODE arm + rendered PSVS images + detector +
// rigid fit + ViSP servo. Each test changes one thing in a shipped config and checks one behaviour
// against the simulator's ground truth.
#include <humanpt/test/config_variant.hpp>
#include <humanpt/test/session_run.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace humanpt;
using humanpt::SessionSummary;

namespace {

const std::string kConfigs = std::string(HUMANPT_SOURCE_DIR) + "/configs/";

std::string variant(const std::string& base, const std::function<void(YAML::Node&)>& edit) {
  return humanpt::test::config_variant(kConfigs + base, HUMANPT_PLUGIN_DIR, "humanpt_loop", edit);
}

SessionSummary run(const std::string& config) {
  return humanpt::test::run_session(config, fs::path(config).replace_extension("").string() + "_out");
}

void expect_within_limits(const SessionSummary& s) {
  EXPECT_EQ(s.limit_violations, 0u);                    // every commanded twist, every cycle
  EXPECT_LE(s.max_cmd_linear_mm_s, 100.0 + 1e-9);
  EXPECT_LE(s.max_cmd_angular_deg_s, 60.0 + 1e-9);
  EXPECT_LE(s.max_flange_linear_mm_s, 100.0 * 1.02);    // and what the arm really did
  EXPECT_LE(s.max_flange_angular_deg_s, 60.0 * 1.02);
}

}  // namespace

TEST(ClosedLoop, ConvergesFromAnInitialOffset) {
  const SessionSummary s = run(variant("sim_static.yaml", [](YAML::Node& c) {
    c["run"]["samples"] = 40;
    c["run"]["initial_offset"] = std::vector<double>{30, -20, 40, 4, -3, 5};
  }));
  ASSERT_GE(s.error_mm_per_cycle.size(), 400u);
  // Gain 1.5/s: from ~55 mm the error is below 0.5 mm after ~4 s (150 cycles); check at 200 cycles.
  for (std::size_t k = 200; k < s.error_mm_per_cycle.size(); ++k)
    ASSERT_LT(s.error_mm_per_cycle[k], 0.5) << "cycle " << k;
  EXPECT_EQ(s.tracking.lost_cycles, 0u);
  expect_within_limits(s);
}

TEST(ClosedLoop, StaticRecordsTheExpectedNumberOfVectors) {
  const SessionSummary s = run(variant("sim_static.yaml", [](YAML::Node& c) { c["run"]["samples"] = 106; }));
  EXPECT_EQ(s.samples, 106u);
  EXPECT_EQ(s.cycles, 106u * 10u);  // one vector at the end of every 10 cycles
  std::ifstream csv(s.csv_path);
  std::string line;
  int data = 0;
  while (std::getline(csv, line))
    if (!line.empty() && line[0] != '#' && line.rfind("t_s", 0) != 0) ++data;
  EXPECT_EQ(data, 106);
  ASSERT_TRUE(s.score.table.has_value());
  EXPECT_LT(s.score.table->mae[0] + s.score.table->mae[1] + s.score.table->mae[2], 0.3);  // mm, against the truth
}

TEST(ClosedLoop, TracksTheCircleWithoutLosingTheTob) {
  const SessionSummary s = run(variant("sim_circle.yaml", [](YAML::Node&) {}));
  EXPECT_EQ(s.tracking.lost_cycles, 0u);
  EXPECT_EQ(s.tracking.partial_cycles, 0u);
  EXPECT_GT(s.samples, 90u);
  ASSERT_TRUE(s.score.deviation);
  EXPECT_LT(s.score.deviation->max_mm, 1.0);
  expect_within_limits(s);
}

TEST(ClosedLoop, TracksTheCircleAtTheSpeedLimit) {
  // The operator at 90 mm/s: the servo saturates at 100 mm/s and must still keep all sources in view.
  const SessionSummary s = run(variant("sim_circle.yaml", [](YAML::Node& c) {
    c["world"]["speed_mm_s"] = 90;
    c["world"]["accel_mm_s2"] = 200;
  }));
  EXPECT_EQ(s.tracking.lost_cycles, 0u);
  EXPECT_EQ(s.tracking.partial_cycles, 0u);
  expect_within_limits(s);
}

TEST(ClosedLoop, LostTobStopsOnTheCurrentLocation) {
  const SessionSummary s = run(variant("sim_static.yaml", [](YAML::Node& c) {
    c["run"]["samples"] = 60;
    c["servo"]["on_loss"] = "stop";
    YAML::Node occ;
    occ["from_s"] = 6.0;
    occ["to_s"] = 9.0;
    c["world"]["occlusions"].push_back(occ);
  }));
  EXPECT_GT(s.tracking.lost_cycles, 90u);  // 3 s / 28 ms = 107 cycles
  EXPECT_EQ(s.tracking.lost_events, 1u);
  EXPECT_EQ(s.tracking.returning_cycles, 0u);
  // Reacquired after the occlusion and converged again.
  EXPECT_LT(s.final_error_mm, 0.5);
  expect_within_limits(s);
}

TEST(ClosedLoop, LostTobReturnsToTheInitialLocation) {
  const SessionSummary s = run(variant("sim_static.yaml", [](YAML::Node& c) {
    c["run"]["samples"] = 60;
    c["run"]["initial_offset"] = std::vector<double>{40, 0, 0, 0, 0, 0};
    c["servo"]["on_loss"] = "return";
    YAML::Node occ;
    occ["from_s"] = 6.0;
    occ["to_s"] = 12.0;
    c["world"]["occlusions"].push_back(occ);
  }));
  EXPECT_GT(s.tracking.returning_cycles, 150u);
  EXPECT_EQ(s.tracking.lost_events, 1u);
  expect_within_limits(s);
}

TEST(ClosedLoop, PositionOnlyWithOneSourceHidden) {
  const SessionSummary s = run(variant("sim_circle.yaml", [](YAML::Node& c) {
    YAML::Node occ;
    occ["from_s"] = 8.0;
    occ["to_s"] = 14.0;
    occ["sources"] = std::vector<std::string>{"C"};
    c["world"]["occlusions"].push_back(occ);
  }));
  EXPECT_GT(s.tracking.partial_cycles, 180u);  // 6 s of position-only control
  EXPECT_EQ(s.tracking.lost_cycles, 0u);       // the two remaining sources kept in view
  expect_within_limits(s);
}
