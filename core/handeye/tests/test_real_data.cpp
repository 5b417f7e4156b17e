// Real eye-in-hand data (ViSP's Franka set, tests/data/visp_franka_eye_in_hand, GPL-2.0+): the board is
// found in every image, and the board's pose in the base seen from each station spreads no more with our fTc
// than with the best closed-form method (the real-data target).
#include <humanpt/camera_calibration/zhang.hpp>
#include <humanpt/handeye/pose_files.hpp>
#include <humanpt/handeye/solver.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

namespace humanpt::handeye {
namespace {

const std::string kDir = HUMANPT_SOURCE_DIR "/tests/data/visp_franka_eye_in_hand";

// The 8 stations of the set (the board found in every image).
std::vector<Station> franka_stations() {
  calib::BoardSpec board;
  board.cols = 9, board.rows = 6, board.square_mm = 23.6;
  std::vector<std::string> images;
  for (int i = 1; i <= 8; ++i) images.push_back(kDir + "/franka_image-" + std::to_string(i) + ".png");
  cv::Size size;
  const auto views = calib::detect_in_images(images, board, size);
  std::vector<Station> st;
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_TRUE(views[i].problem.empty()) << views[i].name << ": " << views[i].problem;
    if (!views[i].problem.empty()) continue;
    Station s;
    s.name = views[i].name;
    s.bTf = read_visp_pose(kDir + "/franka_pose_rPe_" + std::to_string(i + 1) + ".yaml");
    for (std::size_t j = 0; j < views[i].image_px.size(); ++j)
      s.target_mm.emplace_back(views[i].object_mm[j].x, views[i].object_mm[j].y, 0), s.image_px.emplace_back(views[i].image_px[j].x, views[i].image_px[j].y);
    st.push_back(s);
  }
  return st;
}

TEST(RealData, FrankaEyeInHandBoardSpreadsNoMoreThanWithAnyClosedForm) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  EXPECT_EQ(cam.width, 640);
  const std::vector<Station> st = franka_stations();
  ASSERT_EQ(st.size(), 8u);
  const HandEyeResult r = calibrate_hand_eye(st, &cam);
  double best_mm = 1e9, best_deg = 1e9;
  for (const auto& m : r.methods)
    if (m.solution.ok) best_mm = std::min(best_mm, m.spread_mm), best_deg = std::min(best_deg, m.spread_deg);
  for (const auto& m : r.methods)
    std::printf("%-18s %s spread %.3f mm %.4f deg\n", m.solution.method.c_str(), m.solution.ok ? "ok" : "FAILED", m.spread_mm, m.spread_deg);
  std::printf("%-18s    spread %.3f mm %.4f deg, rms %.3f px\n", "refined", r.refined_spread_mm, r.refined_spread_deg, r.rms);
  EXPECT_LE(r.refined_spread_mm, best_mm);
  // The residual is dominated by the arm's own pose error (millimetres at the flange), not by the corners.
  EXPECT_LT(r.rms, 10.0);
  EXPECT_TRUE(r.leave_one_out.done);
  EXPECT_TRUE(r.shuffled.done);
}

// The corners' and the arm's SDs estimated from the data (variance components): the same from two starts,
// and the board's position spreads less than with any closed form (its orientation: docs/calibration.md).
TEST(RealData, FrankaVarianceComponentsDoNotDependOnTheStart) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  const std::vector<Station> st = franka_stations();
  ASSERT_EQ(st.size(), 8u);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false, o.estimate_variances = true;
  o.robot_sd_mm = 1, o.robot_sd_deg = 0.1;
  const HandEyeResult a = calibrate_hand_eye(st, &cam, o);
  o.robot_sd_mm = 5, o.robot_sd_deg = 0.5;
  const HandEyeResult b = calibrate_hand_eye(st, &cam, o);
  ASSERT_TRUE(a.variances.converged && b.variances.converged) << a.variances.note << " / " << b.variances.note;
  std::printf("estimated: corners %.4f px, arm %.3f mm %.4f deg; spread %.3f mm %.4f deg\n", a.variances.observation_sd, a.variances.robot_sd_mm,
              a.variances.robot_sd_deg, a.refined_spread_mm, a.refined_spread_deg);
  EXPECT_NEAR(a.variances.robot_sd_mm, b.variances.robot_sd_mm, 0.01 * a.variances.robot_sd_mm);
  EXPECT_NEAR(a.variances.robot_sd_deg, b.variances.robot_sd_deg, 0.01 * a.variances.robot_sd_deg);
  EXPECT_NEAR(a.variances.observation_sd, b.variances.observation_sd, 1e-3);
  EXPECT_LT(pose_difference(a.fTc, b.fTc).first, 0.01);
  double best_mm = 1e9;
  for (const auto& m : a.methods)
    if (m.solution.ok) best_mm = std::min(best_mm, m.spread_mm);
  EXPECT_LE(a.refined_spread_mm, best_mm);
}

}  // namespace
}  // namespace humanpt::handeye
