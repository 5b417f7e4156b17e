// The solver on rendered images (rendered_stations.hpp): the board rendered at generated stations through
// the test camera's lens with blur and image noise, its corners found by the project's square-grid detector
// through the known lens (detect_board_through_lens), the intrinsics known. The refined fTc must be within its reported SDs of the renderer's truth and closer
// than the worst closed form on the same stations.
#include "rendered_stations.hpp"

#include <humanpt/handeye/solver.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace humanpt::handeye {
namespace {

TEST(HandEyeRendered, RefinedIsWithinItsStandardDeviationsOfTheTruthAndBeatsTheWorstClosedForm) {
  const testing::RenderedCell cell = testing::rendered_cell(false, calib::BoardKind::squares);
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0, ro.seed = 5;
  const calib::CameraModel cam = testing::model_of(cell.camera);
  const testing::RenderedStations rs = testing::detect_stations(testing::render_stations(cell, ro, 17, 8), cell.board, &cam);
  ASSERT_EQ(rs.stations.size(), 8u) << (rs.refused.empty() ? "" : rs.refused.front());
  EXPECT_EQ(rs.half_turns, 0);
  SolverOptions o;
  o.shuffles = 0, o.leave_one_out = false;
  const HandEyeResult r = calibrate_hand_eye(rs.stations, &cam, o);

  // The corners the detector found are good to a fraction of a pixel, and the solver sees that noise.
  EXPECT_LT(r.corner_sigma_px, 0.2);
  EXPECT_GT(r.corner_sigma_px, 0.005);
  const auto e = to_state(r.fTc).as_array(), t = to_state(cell.fTc).as_array();
  for (int k = 0; k < 6; ++k) {
    ASSERT_GT(r.sd.sd_state[k], 0) << k;
    // 4.5 SD: a Gaussian error passes 6 components with probability > 0.9999; a bias of the detector or
    // the solver that the SDs do not cover fails it.
    EXPECT_LT(std::abs(e[k] - t[k]), 4.5 * r.sd.sd_state[k]) << "component " << k << ": error " << e[k] - t[k] << ", SD " << r.sd.sd_state[k];
  }
  const auto [mm, deg] = pose_difference(r.fTc, cell.fTc);
  double worst_mm = 0, worst_deg = 0;
  for (const auto& m : r.methods) {
    if (!m.solution.ok) continue;
    const auto [a, b] = pose_difference(m.solution.fTc, cell.fTc);
    worst_mm = std::max(worst_mm, a), worst_deg = std::max(worst_deg, b);
  }
  std::printf("rendered, 8 stations: refined %.4f mm %.5f deg (SD %.4f %.4f %.4f mm), worst closed form %.4f mm %.5f deg, corners %.4f px\n",
              mm, deg, r.sd.sd_local[0], r.sd.sd_local[1], r.sd.sd_local[2], worst_mm, worst_deg, r.corner_sigma_px);
  EXPECT_LT(mm, worst_mm);
  EXPECT_LT(deg, worst_deg);
}

}  // namespace
}  // namespace humanpt::handeye
