// The simulated operator against the geometry it is configured with.
#include <humanpt/config.hpp>
#include <humanpt/sim_world/operator_path.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

using namespace humanpt;

namespace {

OperatorPath path_of(const std::string& yaml) { return OperatorPath(OperatorParams::from_config(Config::from_string(yaml, "w.yaml"))); }

std::string error_of(const std::string& yaml) {
  try {
    path_of(yaml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OperatorPath, CircleStaysOnItsRadiusFromStartToEnd) {
  const OperatorPath p = path_of("world: {path: circle, centre_mm: [147.5, 1378.5, 448.0], radius_mm: 246, "
                                 "start_deg: 50, end_deg: -50, speed_mm_s: 20, start_delay_s: 1}\n");
  const Vec3 c(147.5, 1378.5, 448.0);
  for (double t = 0; t < p.duration_s(); t += 0.1)
    EXPECT_NEAR((p.wTg(t).translation() - c).norm(), 246, 1e-9) << t;
  const Vec3 start = p.wTg(0).translation(), end = p.wTg(p.duration_s() + 1).translation();
  EXPECT_NEAR(start.x(), 147.5 + 246 * std::sin(deg2rad(50)), 1e-9);
  EXPECT_NEAR(end.x(), 147.5 - 246 * std::sin(deg2rad(50)), 1e-9);
  EXPECT_TRUE(p.finished(p.duration_s() + 0.01));
  EXPECT_FALSE(p.finished(p.duration_s() - 0.5));
}

TEST(OperatorPath, SpeedProfileNeverExceedsTheConfiguredSpeed) {
  const OperatorPath p = path_of("world: {path: circle, speed_mm_s: 30, accel_mm_s2: 50}\n");
  double vmax = 0;
  for (double t = 0; t < p.duration_s(); t += 0.01)
    vmax = std::max(vmax, (p.wTg(t + 0.01).translation() - p.wTg(t).translation()).norm() / 0.01);
  EXPECT_LE(vmax, 30.0 * 1.001);
  EXPECT_GT(vmax, 29.0);
}

TEST(OperatorPath, TrapeziumTipRunsRoundTheEdges) {
  const OperatorPath p = path_of("tob: {tip: [0, 0, 60]}\nworld: {path: trapezium, b1_mm: 451, b2_mm: 361, h_mm: 45, "
                                 "origin_mm: [0, 1000, 400], speed_mm_s: 40}\n");
  const auto& v = p.ideal_polyline();
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NEAR((v[1] - v[0]).norm(), 451, 1e-9);
  EXPECT_NEAR((v[3] - v[2]).norm(), 361, 1e-9);
  EXPECT_NEAR(v[2].z() - v[1].z(), 45, 1e-9);
  EXPECT_NEAR((v[4] - v[0]).norm(), 0, 1e-12);  // closed
  // The tip, not G, is on the edges; G is 60 mm along -w from it.
  const Pose g = p.wTg(3.0), tip = p.wTp(3.0);
  EXPECT_NEAR((tip.translation() - g.translation()).norm(), 60, 1e-9);
  EXPECT_NEAR(tip.translation().y(), 1000, 1e-9);
}

TEST(OperatorPath, TremorStaysWithinItsAmplitude) {
  const OperatorPath still = path_of("world: {path: static}\n");
  const OperatorPath shaky = path_of("world: {path: static, tremor_mm: 0.5, tremor_hz: 7}\n");
  double worst = 0, any = 0;
  for (double t = 0; t < 5; t += 0.005) {
    const Vec3 d = shaky.wTg(t).translation() - still.wTg(t).translation();
    worst = std::max(worst, d.cwiseAbs().maxCoeff());
    any = std::max(any, d.norm());
  }
  EXPECT_LE(worst, 0.5 + 1e-12);
  EXPECT_GT(any, 0.3);
}

TEST(OperatorPath, OcclusionHidesTheNamedSources) {
  const OperatorPath p = path_of("world: {path: static, occlusions: [{from_s: 1, to_s: 2, sources: [B]}]}\n");
  EXPECT_FALSE(p.hidden(0.5)[1]);
  EXPECT_TRUE(p.hidden(1.5)[1]);
  EXPECT_FALSE(p.hidden(1.5)[0]);
  EXPECT_FALSE(p.hidden(2.0)[1]);
}

TEST(OperatorPath, CsvPathInterpolatesAndReportsBadLines) {
  const auto dir = std::filesystem::temp_directory_path() / ("humanpt_op_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "p.csv") << "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,0,1000,400,0,0,-90\n2,20,1000,400,0,0,-90\n";
  const OperatorPath p = path_of("world: {path: csv, csv: " + (dir / "p.csv").string() + "}\n");
  EXPECT_NEAR(p.wTg(1.0).translation().x(), 10, 1e-9);
  EXPECT_NEAR(p.duration_s(), 2, 1e-12);
  std::ofstream(dir / "bad.csv") << "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,0,1000,400,0,0,-90\n1,abc,1000,400,0,0,-90\n";
  const std::string e = error_of("world: {path: csv, csv: " + (dir / "bad.csv").string() + "}\n");
  EXPECT_NE(e.find("bad.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("x_mm: expected a number in [-1000000, 1000000], got 'abc'"), std::string::npos) << e;
  // NaN, inf and a finite but absurd value are refused at their line and column, like a typo.
  const struct { const char* row; const char* message; } cases[] = {
      {"1,nan,1000,400,0,0,-90", "bad.csv:3: x_mm: expected a number in [-1000000, 1000000], got 'nan'"},
      {"1,0,1000,inf,0,0,-90", "bad.csv:3: z_mm: expected a number in [-1000000, 1000000], got 'inf'"},
      {"1,0,1000,400,1e308,0,-90", "bad.csv:3: yaw_deg: expected a number in [-10000, 10000], got '1e308'"},
      {"nan,0,1000,400,0,0,-90", "bad.csv:3: t_s: expected a finite number, got 'nan'"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir / "bad.csv") << "t_s,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg\n0,0,1000,400,0,0,-90\n" << c.row << "\n";
    const std::string m = error_of("world: {path: csv, csv: " + (dir / "bad.csv").string() + "}\n");
    EXPECT_NE(m.find(c.message), std::string::npos) << c.row << ": " << m;
  }
  std::filesystem::remove_all(dir);
}

TEST(OperatorParams, BadValuesNameTheKey) {
  EXPECT_NE(error_of("world: {path: spiral}\n").find("world.path"), std::string::npos);
  EXPECT_NE(error_of("world: {radius_mm: -3}\n").find("world.radius_mm"), std::string::npos);
  EXPECT_NE(error_of("world: {path: csv}\n").find("world.csv"), std::string::npos);
  EXPECT_NE(error_of("world: {spead_mm_s: 3}\n").find("unknown key"), std::string::npos);
}

TEST(OperatorPath, PivotKeepsTheTipOnThePointWhileTheTobTilts) {
  const OperatorPath p = path_of("world: {path: pivot, tip_mm: [3, -4, 60], pivot_mm: [150, 1378, 448], spread_deg: 10, "
                                 "stations: 6, hold_s: 1, move_s: 0.5, marker_s: 2, start_delay_s: 1}\n");
  EXPECT_NEAR(p.duration_s(), 2 + 1 + 6 * 1 + 5 * 0.5, 1e-12);
  const Vec3 pivot(150, 1378, 448), tip(3, -4, 60);
  const Mat3 middle = from_state({0, 0, 0, 0, 0, -90}).linear();  // orientation_deg's default
  double max_tilt_deg = 0;
  for (double t = 0; t < p.duration_s() + 1; t += 0.01) {
    const Pose g = p.wTg(t);
    ASSERT_LT((g * tip - pivot).norm(), 1e-9) << t;                     // tip on P' whatever the tilt
    ASSERT_LT((p.wTp(t).translation() - pivot).norm(), 1e-12) << t;
    max_tilt_deg = std::max(max_tilt_deg, rad2deg(Eigen::AngleAxisd(middle.transpose() * g.linear()).angle()));
  }
  EXPECT_NEAR(max_tilt_deg, 10, 0.05);  // the outer cone (rot_x * rot_y: 10 deg to second order)
  for (int i = 0; i < 6; ++i)  // even stations on the 10 deg cone, odd ones on the 5 deg cone
    EXPECT_NEAR(rad2deg(Eigen::AngleAxisd(middle.transpose() * p.station_rotation(i)).angle()), i % 2 ? 5 : 10, 0.05) << i;
  // Held still at a station (here station 1, from 3 + 1 + 0.5 s), moving between stations.
  EXPECT_LT(Eigen::AngleAxisd(p.wTg(4.6).linear().transpose() * p.wTg(5.4).linear()).angle(), 1e-12);
  EXPECT_LT((p.wTg(4.6).linear() - p.station_rotation(1)).norm(), 1e-12);
  EXPECT_GT(Eigen::AngleAxisd(p.wTg(4.1).linear().transpose() * p.wTg(4.3).linear()).angle(), deg2rad(1));
  EXPECT_FALSE(p.finished(p.duration_s() - 0.1));
  EXPECT_TRUE(p.finished(p.duration_s() + 0.01));
}

TEST(OperatorPath, PivotMarkerIsShownAloneBeforeTheTobAppears) {
  const OperatorPath p = path_of("world: {path: pivot, tip_mm: [0, 0, 60], marker_s: 2, orientation_deg: [0, 0, -90]}\n");
  ASSERT_TRUE(p.marker(1.9));
  EXPECT_LT((p.marker(1.9)->centre_mm - Vec3(150, 1378, 448)).norm(), 1e-12);
  EXPECT_LT((p.marker(1.9)->normal - Vec3(0, -1, 0)).norm(), 1e-12);  // face towards -y, as the TOB's
  EXPECT_EQ(p.hidden(1.9), (std::array<bool, 3>{true, true, true}));
  EXPECT_FALSE(p.marker(2.0));
  EXPECT_EQ(p.hidden(2.0), (std::array<bool, 3>{false, false, false}));
  EXPECT_FALSE(path_of("world: {path: pivot}\n").marker(0));  // marker_s defaults to 0: no marker
}

TEST(OperatorParams, PivotValuesAreChecked) {
  EXPECT_NE(error_of("world: {path: pivot, spread_deg: 60}\n").find("world.spread_deg"), std::string::npos);
  EXPECT_NE(error_of("world: {path: pivot, stations: 0}\n").find("world.stations"), std::string::npos);
  EXPECT_NE(error_of("world: {path: pivot, hold_s: 0}\n").find("world.hold_s"), std::string::npos);
}
