// LiveTipCalibration (the per-cycle logic of calibrate-tip and the window's tip page) on a synthetic
// operator whose tip ^G t_P and pivot P' are known: the mark on P' alone, then pauses at tilts about P'.
#include <humanpt/calibration/live_tip.hpp>
#include "pivot_scene.hpp"

#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace humanpt;
using namespace humanpt::calibration;

namespace {
using pivot_scene::tilted, pivot_scene::mark;
const Vec3& kTip = pivot_scene::kTip_mm;
const Vec3& kPivot = pivot_scene::kPivot_mm;

TipObservation seen(const Pose& wTg) {
  TipObservation o;
  o.tob_seen = true;
  o.wTg = wTg;
  o.pairs = 3;
  o.true_gTp_mm = kTip;
  o.true_wPprime_mm = kPivot;
  return o;
}

// Feeds tilts first..first+n-1 (distinct, >= 2.9 deg apart for the first 8), 20 cycles each, the TOB
// lost between them.
int feed_tilts(LiveTipCalibration& cal, int n, int first = 0) {
  int new_poses = 0;
  for (int s = first; s < first + n; ++s) {
    const double ax = 6 * std::cos(s * 2.4), ay = 6 * std::sin(s * 2.4) + (s % 2 ? 3 : -3);
    for (int k = 0; k < 20; ++k) new_poses += cal.add(seen(tilted(ax, ay)));
    new_poses += cal.add(TipObservation{});  // lost while moving: the pause ends
  }
  return new_poses;
}
}  // namespace

TEST(TipCalibrationParams, DefaultsWithoutASectionAndTheKeysRead) {
  const TipCalibrationParams d = TipCalibrationParams::from_config(Config::from_string("run: {}\n"));
  EXPECT_EQ(d.poses, 30);
  EXPECT_EQ(d.method, TipMethod::Pivot);
  EXPECT_FALSE(d.point_mm);
  EXPECT_EQ(d.limits.max_condition_number, 100);
  const TipCalibrationParams p = TipCalibrationParams::from_config(Config::from_string(
      "calibration:\n  poses: 12\n  method: paper\n  point_mm: [1, 2, 3]\n  min_cycles: 5\n"));
  EXPECT_EQ(p.poses, 12);
  EXPECT_EQ(p.method, TipMethod::Paper);
  ASSERT_TRUE(p.point_mm);
  EXPECT_EQ(*p.point_mm, Vec3(1, 2, 3));
  EXPECT_EQ(p.stations.min_cycles, 5);
}

TEST(TipCalibrationParams, BadValuesNameTheKey) {
  auto message = [](const std::string& yaml) {
    try {
      TipCalibrationParams::from_config(Config::from_string(yaml, "cal.yaml"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("calibration: {method: lsq}\n").find("calibration.method"), std::string::npos);
  EXPECT_NE(message("calibration: {method: lsq}\n").find("expected pivot or paper"), std::string::npos);
  EXPECT_NE(message("calibration: {poses: 2}\n").find("calibration.poses"), std::string::npos);
  EXPECT_NE(message("calibration: {pose: 12}\n").find("calibration.pose"), std::string::npos);
  EXPECT_NE(message("calibration: {steady_mm: 0}\n").find("cal.yaml"), std::string::npos);
  EXPECT_NE(message("calibration: {steady_mm: 0}\n").find("calibration.steady_mm"), std::string::npos);
}

TEST(LiveTipCalibration, MarkThenTiltsGiveTheTipByBothMethods) {
  TipCalibrationParams p;
  p.poses = 8;
  LiveTipCalibration cal(p);
  EXPECT_EQ(cal.phase(), TipPhase::Waiting);
  const Pose fTc = from_state({0, 0, 120, 0, 0, 0});
  for (int k = 0; k < 30; ++k) {  // the servo moves while the mark is seen
    Pose wTf = Pose::Identity();
    wTf.linear() = rot_x(deg2rad(180));
    wTf.translation() = kPivot + Vec3(k, -2.0 * k, 720);
    EXPECT_FALSE(cal.add(mark(wTf, fTc)));
  }
  EXPECT_EQ(cal.phase(), TipPhase::MeasuringPoint);
  EXPECT_EQ(cal.point_samples(), 30u);
  ASSERT_TRUE(cal.point_mm());
  EXPECT_LT((*cal.point_mm() - kPivot).norm(), 1e-9);  // eq. 10-11 is exact on exact data

  EXPECT_EQ(feed_tilts(cal, 2), 2);
  EXPECT_FALSE(cal.pivot());  // 2 poses: the pivot solve needs 3
  ASSERT_TRUE(cal.paper());   // P' known: eq. 12-13 runs from the first pose
  EXPECT_EQ(cal.phase(), TipPhase::TobNotInView);
  EXPECT_FALSE(cal.complete());

  EXPECT_EQ(feed_tilts(cal, 6, 2), 6);
  EXPECT_TRUE(cal.complete());
  ASSERT_TRUE(cal.pivot());
  EXPECT_EQ(cal.pivot()->n_poses, 8u);
  EXPECT_LT((cal.pivot()->gTp_mm - kTip).norm(), 1e-6);
  EXPECT_LT((cal.pivot()->wPivot_mm - kPivot).norm(), 1e-6);
  EXPECT_LT((cal.paper()->gTp_mm - kTip).norm(), 1e-9);
  EXPECT_EQ(cal.chosen(), &*cal.pivot());
  // Marks seen after the TOB are not P' (the tip is on it): no new samples.
  cal.add(mark(Pose::Identity(), fTc));
  EXPECT_EQ(cal.point_samples(), 30u);

  const TipProgress g = cal.progress();
  EXPECT_EQ(g.poses, 8u);
  EXPECT_EQ(g.poses_wanted, 8);
  EXPECT_TRUE(g.point_measured);
  ASSERT_EQ(g.residual_mm.size(), 8u);
  for (double r : g.residual_mm) EXPECT_LT(r, 1e-6);
  ASSERT_TRUE(g.true_gTp_mm);
  EXPECT_EQ(*g.true_gTp_mm, kTip);
  ASSERT_TRUE(g.chosen());
  EXPECT_EQ(g.chosen()->gTp_mm, cal.pivot()->gTp_mm);
}

TEST(LiveTipCalibration, PaperWithoutAPointHasNoChosenEstimate) {
  TipCalibrationParams p;
  p.method = TipMethod::Paper;
  LiveTipCalibration cal(p);
  feed_tilts(cal, 4);
  EXPECT_TRUE(cal.pivot());
  EXPECT_FALSE(cal.paper());
  EXPECT_EQ(cal.chosen(), nullptr);
  EXPECT_EQ(cal.progress().chosen(), nullptr);
}

TEST(LiveTipCalibration, APauseUnderWayEndsWithTheRun) {
  LiveTipCalibration cal(TipCalibrationParams{});
  feed_tilts(cal, 3);
  for (int k = 0; k < 20; ++k) cal.add(seen(tilted(-9, 9)));
  EXPECT_EQ(cal.poses().size(), 3u);
  EXPECT_TRUE(cal.finish());
  EXPECT_EQ(cal.poses().size(), 4u);
  EXPECT_EQ(cal.pivot()->n_poses, 4u);  // the estimate follows the last pose
}

TEST(LiveTipCalibration, WritesWhatCalibrateTipWrites) {
  const auto dir = std::filesystem::temp_directory_path() / ("live_tip_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TipCalibrationParams p;
  p.point_mm = kPivot;
  LiveTipCalibration cal(p);
  feed_tilts(cal, 5);
  const TipFiles f = cal.write_outputs(dir.string(), cal.chosen());
  EXPECT_EQ(f.yaml, (dir / "tob_tip.yaml").string());
  const YAML::Node y = YAML::LoadFile(f.yaml);
  EXPECT_NEAR(y["tip"][0].as<double>(), kTip.x(), 1e-4);
  EXPECT_NEAR(y["tip"][2].as<double>(), kTip.z(), 1e-4);
  EXPECT_EQ(y["poses"].as<int>(), 5);
  std::ifstream csv(f.poses_csv);
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 6);
  EXPECT_TRUE(std::filesystem::exists(f.plot));
  EXPECT_TRUE(std::filesystem::exists(dir / "poses.csv-metadata.json"));
  ASSERT_FALSE(f.error_json.empty());  // the observations carried the truth
  // Without an estimate: poses.csv only.
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const TipFiles none = cal.write_outputs(dir.string(), nullptr);
  EXPECT_TRUE(none.yaml.empty());
  EXPECT_TRUE(std::filesystem::exists(none.poses_csv));
  EXPECT_FALSE(std::filesystem::exists(dir / "tob_tip.yaml"));
  // A folder that cannot be written: the error names the file.
  try {
    cal.write_outputs((dir / "no" / "such").string(), cal.chosen());
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tob_tip.yaml"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}
