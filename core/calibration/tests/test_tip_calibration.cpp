#include <humanpt/calibration/tip_calibration.hpp>

#include <humanpt/errors.hpp>
#include <humanpt/test/small_tmpfs.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <random>

using namespace humanpt;
using namespace humanpt::calibration;

namespace {
const Vec3 kTip(3.0, -4.0, 60.0);
const Vec3 kPivot(100, 1300, 450);

// TOB poses rotated about the pivot by up to `spread_deg` about random axes, tip on the pivot.
std::vector<Pose> pivot_poses(std::size_t n, double spread_deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Pose> out;
  for (std::size_t i = 0; i < n; ++i) {
    Pose T = Pose::Identity();
    T.linear() = rot_z(deg2rad(-90)) * rot_x(deg2rad(spread_deg * u(rng))) * rot_y(deg2rad(spread_deg * u(rng)));
    T.translation() = kPivot - T.linear() * kTip;
    out.push_back(T);
  }
  return out;
}
}  // namespace

TEST(TipGeometric, OnTheWAxis) {
  const TipResult r = tip_geometric(60);
  EXPECT_EQ(r.gTp_mm, Vec3(0, 0, 60));
  EXPECT_EQ(r.method, TipMethod::Geometric);
}

TEST(TipPivot, RecoversTheTipExactlyWithoutNoise) {
  const TipResult r = tip_pivot(pivot_poses(30, 20, 1));
  EXPECT_LT((r.gTp_mm - kTip).norm(), 1e-9);
  EXPECT_LT((r.wPivot_mm - kPivot).norm(), 1e-9);
  EXPECT_LT(r.residual_rms_mm, 1e-9);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(TipPivot, WithinHalfAMillimetreWithNoise) {
  // 0.1 mm and 0.05 deg per pose: about what the PSVS measures at 600 mm (docs/experiments.md).
  auto poses = pivot_poses(30, 20, 2);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (auto& T : poses) {
    T.translation() += 0.1 * Vec3(n(rng), n(rng), n(rng));
    T.linear() = T.linear() * Eigen::AngleAxisd(deg2rad(0.05) * n(rng), Vec3(n(rng), n(rng), n(rng)).normalized())
                                  .toRotationMatrix();
  }
  const TipResult r = tip_pivot(poses);
  EXPECT_LT((r.gTp_mm - kTip).norm(), 0.5);
  EXPECT_GT(r.residual_rms_mm, 0.01);
  EXPECT_LT(r.residual_rms_mm, 0.5);
}

TEST(TipPivot, SimilarPosesWarn) {
  const TipResult r = tip_pivot(pivot_poses(30, 1, 4));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("poses too similar"), std::string::npos);
  EXPECT_NE(r.warnings[0].find("min_rotation_spread_deg"), std::string::npos);
}

TEST(TipPivot, TooFewPosesNameTheCount) {
  try {
    tip_pivot(pivot_poses(2, 20, 5));
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 poses, got 2"), std::string::npos) << e.what();
  }
}

TEST(TipPaper, Eq10To13OnSyntheticData) {
  Pose fTc = Pose::Identity();
  fTc.translation() = Vec3(0, 0, 120);
  // Eq. 10-11: P' seen from 5 robot poses.
  std::vector<CameraSample> look;
  for (int i = 0; i < 5; ++i) {
    CameraSample s;
    s.wTf = Pose::Identity();
    s.wTf.linear() = rot_z(deg2rad(10.0 * i)) * rot_x(deg2rad(-90));
    s.wTf.translation() = Vec3(100 + 5 * i, 600, 450);
    s.cP_mm = (s.wTf * fTc).inverse() * kPivot;
    look.push_back(s);
  }
  const Vec3 wP = measure_point_eq10_11(look, fTc);
  EXPECT_LT((wP - kPivot).norm(), 1e-9);
  // Eq. 12-13: the tip on P', the TOB rotated, the camera somewhere that sees it.
  std::vector<CameraSample> states;
  for (const Pose& wTg : pivot_poses(10, 20, 6)) {
    CameraSample s;
    s.wTf = look[0].wTf;
    s.cTg = (s.wTf * fTc).inverse() * wTg;
    states.push_back(s);
  }
  const TipResult r = tip_paper_eq12_13(states, fTc, wP);
  EXPECT_LT((r.gTp_mm - kTip).norm(), 1e-9);
  EXPECT_EQ(r.method, TipMethod::Paper);
  EXPECT_EQ(r.n_poses, 10u);
}

TEST(TipPaper, Eq12_13FromWorldPosesIsExactWithoutNoise) {
  const TipResult r = tip_paper_eq12_13(pivot_poses(10, 15, 4), kPivot);
  EXPECT_LT((r.gTp_mm - kTip).norm(), 1e-9);
  EXPECT_LT(r.residual_rms_mm, 1e-9);
  EXPECT_EQ(r.n_poses, 10u);
  EXPECT_THROW(tip_paper_eq12_13(std::vector<Pose>{}, kPivot), std::invalid_argument);
}

// calibrate-tip printed "wrote tob_tip.yaml" for a file of 0 bytes on a full disk. The writer now fails
// with the path and the reason and leaves no file (the command prints "wrote" only after it returns).
TEST(TipYaml, FullDiskFailsWithThePathAndLeavesNoFile) {
  humanpt::test::SmallTmpfs fs("64k");
  HUMANPT_REQUIRE_TMPFS(fs);
  fs.fill();
  const std::string path = fs.file("tob_tip.yaml");
  try {
    write_tip_yaml(path, tip_pivot(pivot_poses(30, 20, 1)));
    FAIL() << "written on a full disk";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot write: No space left on device");
  }
  EXPECT_EQ(fs.files(), std::vector<std::string>{"filler"});
}

TEST(TipYaml, NonFiniteTipIsNotWritten) {
  TipResult r = tip_geometric(60);
  r.gTp_mm.x() = std::nan("");
  const std::string path = ::testing::TempDir() + "/nan_tip.yaml";
  EXPECT_THROW(write_tip_yaml(path, r), InputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}
