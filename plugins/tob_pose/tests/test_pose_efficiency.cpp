// The whole measurement (detector, disc-fit centres, rigid fit) against the Cramer-Rao bound of the
// images it reads: the static experiment's converged pose, 200 frames of fresh sigma = 2 noise.
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/pose/tob_pose.hpp>
#include <humanpt/psvs/pose_bound.hpp>
#include <humanpt/psvs/renderer.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace humanpt {
namespace {

// Per-frame SD of the six pose parameters (G's own axes, as moved_in_g) over the bound's SD.
std::array<double, 6> sd_over_bound(CentreMethod centre) {
  const PsvsModel model{PsvsParams{}};
  const TobLayout layout{};
  RenderOptions o;  // as configs/sim_static.yaml
  o.background_grey = 20;
  o.source_grey = 200;
  o.blur_sigma_px = 0.5;
  o.noise_sigma = 2;
  o.noise_everywhere = false;
  const PsvsRenderer renderer(model, o);
  RenderOptions clean = o;
  clean.noise_sigma = 0;
  const Pose cTg(Eigen::Translation3d(0, 0, 600));
  const Mat6 crb = tob_pose_information(PsvsRenderer(model, clean), layout, cTg).inverse();

  DetectorParams dp;
  dp.threshold_mode = ThresholdMode::Adaptive;
  dp.centre = centre;
  TobDetector detector(model, layout, dp);
  RigidFitEstimator estimator(model, layout, PoseParams{});
  const auto discs = tob_discs(layout, cTg);
  std::vector<Eigen::Matrix<double, 6, 1>> errors;
  cv::Mat image;
  for (int f = 1; f <= 200; ++f) {
    renderer.render(discs, image, static_cast<std::uint64_t>(f));
    const PoseResult p = estimator.estimate(detector.detect(image));
    EXPECT_TRUE(p.ok) << "frame " << f;
    if (!p.ok) continue;
    const Pose delta = cTg.inverse() * p.cTg;
    const Eigen::AngleAxisd aa(delta.linear());
    Eigen::Matrix<double, 6, 1> e;
    e << delta.translation(), aa.angle() * aa.axis();
    errors.push_back(e);
  }
  std::array<double, 6> ratio{};
  for (int k = 0; k < 6; ++k) {
    double mean = 0, ss = 0;
    for (const auto& e : errors) mean += e[k] / errors.size();
    for (const auto& e : errors) ss += (e[k] - mean) * (e[k] - mean);
    ratio[k] = std::sqrt(ss / (errors.size() - 1)) / std::sqrt(crb(k, k) * (o.noise_sigma * o.noise_sigma + 1.0 / 12));
  }
  return ratio;
}

TEST(PoseEfficiency, DiscFitCentresReachTheCramerRaoBoundAndTheMeanDoesNot) {
  const char* names[6] = {"t_u", "t_v", "t_w", "r_u", "r_v", "r_w"};
  const auto fit = sd_over_bound(CentreMethod::DiscFit), mean = sd_over_bound(CentreMethod::Mean);
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE(std::string(names[k]) + ": disc fit " + std::to_string(fit[k]) + ", mean " + std::to_string(mean[k]));
    // 200 frames: the SD's own sampling error is 5%. Below 0.85 would mean the noise is not what the
    // bound assumes; above 1.2 the estimator lost information.
    EXPECT_GT(fit[k], 0.85);
    EXPECT_LT(fit[k], 1.2);
    EXPECT_GT(mean[k], 1.3);
  }
}

}  // namespace
}  // namespace humanpt
