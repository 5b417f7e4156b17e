// StationCollector against a synthetic measurement stream with known pauses.
#include <humanpt/calibration/station_collector.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanpt;
using namespace humanpt::calibration;

namespace {
Pose tilted(double ax_deg, double ay_deg) {
  Pose T = Pose::Identity();
  T.linear() = rot_z(deg2rad(-90)) * rot_x(deg2rad(ax_deg)) * rot_y(deg2rad(ay_deg));
  T.translation() = Vec3(150, 1378, 448) - T.linear() * Vec3(0, 0, 60);
  return T;
}
}  // namespace

TEST(StationCollector, TakesTheMeanOfEachPauseAndSkipsTheMotion) {
  StationCollector c;  // min 10 cycles, 0.5 deg / 1 mm steady, 1.5 deg apart
  std::mt19937 rng(3);
  std::normal_distribution<double> noise_deg(0, 0.05);
  const double stations[][2] = {{0, 0}, {8, 0}, {8, 8}};
  int new_stations = 0;
  for (int s = 0; s < 3; ++s) {
    for (int k = 0; k < 40; ++k)  // pause: 40 noisy measurements
      new_stations += c.add(tilted(stations[s][0] + noise_deg(rng), stations[s][1] + noise_deg(rng)));
    if (s < 2)
      for (int k = 1; k <= 20; ++k) {  // motion to the next station: 0.4 deg per cycle, never steady
        const double f = k / 21.0;
        new_stations += c.add(tilted(stations[s][0] + f * (stations[s + 1][0] - stations[s][0]),
                                     stations[s][1] + f * (stations[s + 1][1] - stations[s][1])));
      }
  }
  new_stations += c.interrupt();  // the last pause ends when the TOB is lost
  ASSERT_EQ(new_stations, 3);
  ASSERT_EQ(c.stations().size(), 3u);
  for (int s = 0; s < 3; ++s) {
    const Pose truth = tilted(stations[s][0], stations[s][1]);
    // 40 samples of 0.05 deg noise: the mean is within 0.05 deg (6 sigma of the mean); a motion
    // sample merged into a pause would pull it by > 0.01 deg per sample.
    EXPECT_LT(rad2deg(Eigen::AngleAxisd(truth.linear().transpose() * c.stations()[s].linear()).angle()), 0.05) << s;
    // Motion steps (0.38 deg) below steady_deg can join a pause at either end: at most one or two.
    EXPECT_GE(c.station_cycles()[s], 38) << s;
    EXPECT_LE(c.station_cycles()[s], 44) << s;
  }
}

TEST(StationCollector, ShortPausesAndRepeatsDoNotCount) {
  StationCollector c;
  for (int k = 0; k < 9; ++k) c.add(tilted(0, 0));  // 9 < 10 cycles
  EXPECT_FALSE(c.add(tilted(5, 0)));
  for (int k = 0; k < 20; ++k) c.add(tilted(5, 0));
  EXPECT_TRUE(c.add(tilted(6.4, 0)));  // the 5 deg pause ends: first station
  for (int k = 0; k < 20; ++k) c.add(tilted(6.4, 0));
  EXPECT_FALSE(c.interrupt());  // 1.4 deg from the first station (< min_separation_deg 1.5): a repeat
  EXPECT_EQ(c.rejected_repeats(), 1);
  EXPECT_FALSE(c.interrupt());  // nothing pending
  EXPECT_EQ(c.stations().size(), 1u);
}
