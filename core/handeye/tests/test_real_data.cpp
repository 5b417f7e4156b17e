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

TEST(RealData, FrankaEyeInHandBoardSpreadsNoMoreThanWithAnyClosedForm) {
  if (!std::filesystem::exists(kDir + "/franka_camera.xml")) GTEST_SKIP() << kDir << " not found";
  const calib::CameraModel cam = read_camera(kDir + "/franka_camera.xml");
  EXPECT_EQ(cam.width, 640);
  calib::BoardSpec board;
  board.cols = 9, board.rows = 6, board.square_mm = 23.6;
  std::vector<std::string> images;
  for (int i = 1; i <= 8; ++i) images.push_back(kDir + "/franka_image-" + std::to_string(i) + ".png");
  cv::Size size;
  const auto views = calib::detect_in_images(images, board, size);
  std::vector<Station> st;
  for (std::size_t i = 0; i < views.size(); ++i) {
    ASSERT_TRUE(views[i].problem.empty()) << views[i].name << ": " << views[i].problem;
    Station s;
    s.name = views[i].name;
    s.bTf = read_visp_pose(kDir + "/franka_pose_rPe_" + std::to_string(i + 1) + ".yaml");
    for (std::size_t j = 0; j < views[i].image_px.size(); ++j)
      s.target_mm.emplace_back(views[i].object_mm[j].x, views[i].object_mm[j].y, 0), s.image_px.emplace_back(views[i].image_px[j].x, views[i].image_px[j].y);
    st.push_back(s);
  }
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

}  // namespace
}  // namespace humanpt::handeye
