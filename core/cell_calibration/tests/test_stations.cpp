// The station generator against the arm's own kinematics (the sim_robot plugin's ArmKinematics, loaded
// at run time) and geometry computed independently here; the degenerate-set refusals.
#include <humanpt/cell_calibration/calibrate.hpp>
#include <humanpt/cell_calibration/stations.hpp>
#include <humanpt/errors.hpp>

#include "sim_cell.hpp"

#include <gtest/gtest.h>

namespace humanpt::cellcal {
namespace {

struct Arm {
  SessionParts parts;
  const ArmKinematics* kin = nullptr;
  ArmKinematics::JointVector seed;
  explicit Arm(const Config& c) : parts(SessionParts::robot_only(c)) {
    kin = parts.robot->arm_kinematics();
    seed = ArmKinematics::JointVector::Zero(6);
    RobotState s;
    if (parts.robot->start() != RobotStatus::Fault && parts.robot->read(s) == RobotStatus::Ok && s.q_rad.size() == 6)
      seed = Eigen::Map<const Eigen::VectorXd>(s.q_rad.data(), 6);
    parts.robot->stop();
  }
};

TEST(Stations, FifteenReachableStationsLookAtTheTargetFromDz) {
  const Config c = test::sim_config();
  Arm arm(c);
  ASSERT_NE(arm.kin, nullptr) << "sim_robot offers ArmKinematics";
  const Pose wTt = test::sim_tob(c), fTc = CellParams::from_config(c).fTc;
  StationSpec spec;  // 15 stations, dz 600 +- 80 mm, tilt 20 deg, spin 25 deg, aim 40 mm
  const StationSet set = generate_stations(spec, wTt, fTc, *arm.kin, arm.seed);
  ASSERT_EQ(set.stations.size(), 15u);
  std::vector<Pose> wTf;
  for (const Station& s : set.stations) {
    // The joint solution really reaches the pose, inside the limits, away from singularities.
    const Pose fk = arm.kin->forward(s.q_rad);
    EXPECT_LT((fk.translation() - s.wTf.translation()).norm(), 1e-3);
    EXPECT_LT(rotation_angle_deg(fk.linear(), s.wTf.linear()), 1e-4);
    EXPECT_GE(rad2deg(arm.kin->limit_margin_rad(s.q_rad)), spec.min_joint_margin_deg - 1e-9);
    EXPECT_GE(arm.kin->manipulability(s.q_rad), spec.min_manipulability);
    // The camera: ^W T_C = ^W T_F ^F T_C; its optical axis passes within aim_spread of the target's origin,
    // which lies dz +- depth_spread ahead; its tilt from the target's normal is at most tilt_deg.
    EXPECT_LT((s.wTc.matrix() - (s.wTf * fTc).matrix()).norm(), 1e-9);
    const Vec3 p = s.wTc.inverse() * wTt.translation();  // target origin in C
    EXPECT_GT(p.z(), spec.dz_mm - spec.depth_spread_mm - spec.aim_spread_mm);
    EXPECT_LT(p.z(), spec.dz_mm + spec.depth_spread_mm + spec.aim_spread_mm);
    EXPECT_LT(p.head<2>().norm(), spec.aim_spread_mm * 1.01);
    const double tilt = rad2deg(std::acos(s.wTc.linear().col(2).dot(wTt.linear().col(2))));
    EXPECT_LE(tilt, spec.tilt_deg + 1e-6);
    wTf.push_back(s.wTf);
  }
  SpreadCheck f;
  EXPECT_EQ(check_spread(wTf, &f), "");
  EXPECT_GT(f.axis_spread_deg, 60) << "relative rotations about clearly different axes";
  EXPECT_GT(f.max_relative_rotation_deg, 25);
  // Deterministic.
  const StationSet again = generate_stations(spec, wTt, fTc, *arm.kin, arm.seed);
  for (std::size_t i = 0; i < set.stations.size(); ++i)
    EXPECT_TRUE(again.stations[i].wTf.isApprox(set.stations[i].wTf, 1e-12));
}

TEST(Stations, ATargetOutOfReachIsRefusedWithTheReason) {
  const Config c = test::sim_config();
  Arm arm(c);
  ASSERT_NE(arm.kin, nullptr);
  Pose far = test::sim_tob(c);
  far.translation() += Vec3(0, 4000, 0);  // 4 m beyond the arm's 1.25 m reach
  try {
    generate_stations(StationSpec{}, far, CellParams::from_config(c).fTc, *arm.kin, arm.seed);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 of 15 stations are reachable"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("out of reach"), std::string::npos) << e.what();
  }
}

TEST(Stations, BadSpecIsRefused) {
  StationSpec s;
  s.count = 2;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  const Config bad = Config::from_string("cell_calibration: {stations: {count: 15, tilt: 20}}\n", "bad.yaml");
  EXPECT_THROW(StationSpec::from_config(bad.section("cell_calibration").child("stations")), ConfigError);
  const Config neg = Config::from_string("cell_calibration: {stations: {dz_mm: -5}}\n", "neg.yaml");
  try {
    StationSpec::from_config(neg.section("cell_calibration").child("stations"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dz_mm"), std::string::npos) << e.what();
  }
}

// The operator's stations (cell_calibration.stations.flange_poses): taken as given, in order, each one's
// reach checked; one out of reach is refused by its index, not skipped. Truth: a generated set's poses.
TEST(Stations, TheOperatorsFlangePosesAreTakenAsGivenAndOneOutOfReachIsRefused) {
  const Config c = test::sim_config();
  Arm arm(c);
  ASSERT_NE(arm.kin, nullptr);
  const Pose wTt = test::sim_tob(c), fTc = CellParams::from_config(c).fTc;
  StationSpec generated;
  generated.count = 6;
  const StationSet ref = generate_stations(generated, wTt, fTc, *arm.kin, arm.seed);
  StationSpec spec;
  for (const Station& s : ref.stations) spec.flange_poses_w.push_back(to_state(s.wTf));
  spec.count = 5;  // the first five of six
  const StationSet set = generate_stations(spec, wTt, fTc, *arm.kin, arm.seed);
  ASSERT_EQ(set.stations.size(), 5u);
  EXPECT_EQ(set.candidates_tried, 5);
  for (std::size_t i = 0; i < set.stations.size(); ++i) {
    EXPECT_LT((set.stations[i].wTf.translation() - ref.stations[i].wTf.translation()).norm(), 1e-6) << i;
    EXPECT_LT(rotation_angle_deg(set.stations[i].wTf.linear(), ref.stations[i].wTf.linear()), 1e-6) << i;
    EXPECT_LT((arm.kin->forward(set.stations[i].q_rad).translation() - set.stations[i].wTf.translation()).norm(), 1e-3) << i;
    EXPECT_TRUE(set.stations[i].wTc.isApprox(set.stations[i].wTf * fTc, 1e-12));
  }
  spec.flange_poses_w[2].y_mm += 4000;  // 4 m beyond the arm's reach
  try {
    generate_stations(spec, wTt, fTc, *arm.kin, arm.seed);
    FAIL() << "an unreachable operator's station was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("flange_poses[2]: out of reach"), std::string::npos) << e.what();
  }
  spec.count = 7;
  EXPECT_THROW(generate_stations(spec, wTt, fTc, *arm.kin, arm.seed), InputError);  // more than listed
}

// End to end through the calibration run (what calibrate-cell and calibrate-handeye --config call): the arm
// visits the operator's stations, in their order, and the run's station poses are the ones given.
TEST(Stations, TheCalibrationRunVisitsTheOperatorsStations) {
  const Config base = test::sim_config();
  Arm arm(base);
  ASSERT_NE(arm.kin, nullptr);
  StationSpec generated;
  generated.count = 6;
  const StationSet ref =
      generate_stations(generated, test::sim_tob(base), CellParams::from_config(base).fTc, *arm.kin, arm.seed);
  std::string poses = "cell_calibration:\n  settle_s: 0.3\n  stations:\n    flange_poses:\n";
  char line[200];
  for (const Station& s : ref.stations) {
    const StateVector v = to_state(s.wTf);
    std::snprintf(line, sizeof line, "      - [%.6f, %.6f, %.6f, %.6f, %.6f, %.6f]\n", v.x_mm, v.y_mm, v.z_mm, v.yaw_deg,
                  v.pitch_deg, v.roll_deg);
    poses += line;
  }
  RunOptions o;
  o.handle_signals = false;
  const CalibrationRun run = run_calibration(test::sim_config(poses), o);
  ASSERT_TRUE(run.acquisition.completed()) << run.acquisition.end_detail;
  ASSERT_EQ(run.campaign.station_wTf.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {  // the arm's reported pose at each station against the given one
    EXPECT_LT((run.campaign.station_wTf[i].translation() - ref.stations[i].wTf.translation()).norm(), 0.5) << i;
    EXPECT_LT(rotation_angle_deg(run.campaign.station_wTf[i].linear(), ref.stations[i].wTf.linear()), 0.05) << i;
  }
}

TEST(Stations, TheOperatorsFlangePosesAreCheckedWhereTheyAreRead) {
  auto error = [](const std::string& stations) {
    try {
      StationSpec::from_config(Config::from_string("stations:\n" + stations, "cal.yaml").section("stations"));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string three = "  flange_poses:\n    - [800, 0, 600, 0, 90, 0]\n    - [810, 0, 600, 0, 80, 0]\n"
                            "    - [800, 10, 600, 10, 90, 0]\n";
  EXPECT_EQ(error(three), "accepted");
  EXPECT_EQ(StationSpec::from_config(Config::from_string("stations:\n" + three, "c.yaml").section("stations")).count, 3);
  EXPECT_NE(error("  flange_poses:\n    - [800, 0, 600, 0, 90, 0]\n    - [800, .nan, 600, 0, 90, 0]\n"
                  "    - [800, 10, 600, 10, 90, 0]\n").find("cal.yaml:4"), std::string::npos);
  EXPECT_NE(error("  flange_poses:\n    - [800, 0, 600, 0, 90, 0]\n    - [800, 0, 600, 0, 90]\n"
                  "    - [800, 10, 600, 10, 90, 0]\n").find("flange_poses[1]"), std::string::npos);
  EXPECT_NE(error("  flange_poses:\n    - [800, 0, 600, 0, 90, 0]\n    - [800, 0, 1e9, 0, 90, 0]\n"
                  "    - [800, 10, 600, 10, 90, 0]\n").find("flange_poses[1]"), std::string::npos);
  EXPECT_NE(error("  flange_poses:\n    - [800, 0, 600, 0, 90, 0]\n").find("a list of 3 to 200"), std::string::npos);
  EXPECT_NE(error(three + "  count: 4\n").find("at most the 3 stations"), std::string::npos);
}

TEST(SpreadCheck, DegenerateSetsAreRefusedWithTheReason) {
  const Pose base = from_state({800, 0, 600, 0, 90, 0});
  auto turned = [&](const Vec3& axis, double deg) {
    Pose p = base;
    p.rotate(Eigen::AngleAxisd(deg2rad(deg), axis.normalized()));
    p.translation() += Vec3(deg, -deg, 0.5 * deg);
    return p;
  };
  EXPECT_NE(check_spread({base, turned(Vec3::UnitX(), 20)}).find("at least 3"), std::string::npos);
  // All motions about the flange z axis (parallel rotation axes).
  const std::string parallel = check_spread({base, turned(Vec3::UnitZ(), 10), turned(Vec3::UnitZ(), 25),
                                             turned(Vec3::UnitZ(), -15)});
  EXPECT_NE(parallel.find("nearly the same axis"), std::string::npos) << parallel;
  // No rotation at all (translations only).
  const std::string flat = check_spread({base, turned(Vec3::UnitX(), 0.5), turned(Vec3::UnitY(), 0.8)});
  EXPECT_NE(flat.find("no two stations differ"), std::string::npos) << flat;
  // A usable set: about x and y.
  EXPECT_EQ(check_spread({base, turned(Vec3::UnitX(), 15), turned(Vec3::UnitY(), 15)}), "");
}

}  // namespace
}  // namespace humanpt::cellcal
