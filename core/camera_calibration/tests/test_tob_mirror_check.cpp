// The live mirror check from the TOB: rotations of the left virtual camera recovered from one frame's six
// blob centres (the true misaligned model's projections plus noise, in shuffled order, with a spurious blob),
// and from the detector's blobs on complex images rendered through the misaligned camera.
#include <humanpt/camera_calibration/tob_mirror_check.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <random>

namespace humanpt::calib {
namespace {

PsvsModel misaligned(const Vec3& deg) {
  PsvsParams p;
  p.left_rotation_deg = deg;
  return PsvsModel(p);
}

class FromBlobCentres : public ::testing::TestWithParam<Vec3> {};

TEST_P(FromBlobCentres, RecoverTheRotation) {
  const TobLayout layout;
  const PsvsModel truth = misaligned(GetParam()), parallel{PsvsParams{}};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  std::uniform_real_distribution<double> U(-1, 1);
  double worst = 0, worst_z = 0;
  Vec3 mean = Vec3::Zero();
  for (int frame = 0; frame < 20; ++frame) {
    // The TOB at 450-750 mm, anywhere in the middle of the view, tilted up to 30 deg.
    const Vec3 t(80 * U(rng), 60 * U(rng), 600 + 150 * U(rng));
    const Pose cTg = Pose(Eigen::Translation3d(t) * Eigen::AngleAxisd(deg2rad(30) * U(rng), Vec3(U(rng), U(rng), 0.3).normalized()));
    std::vector<Vec2> blobs;
    for (const Vec3& g : layout.sources_in_g()) {
      const auto s = truth.project(cTg * g);
      ASSERT_TRUE(s);
      blobs.push_back(s->right + Vec2(noise(rng), noise(rng)));
      blobs.push_back(s->left + Vec2(noise(rng), noise(rng)));
    }
    blobs.push_back(Vec2(300 + 600 * (U(rng) + 1) / 2, 200 + 500 * (U(rng) + 1) / 2));  // a reflection
    std::shuffle(blobs.begin(), blobs.end(), rng);
    const TobMirrorEstimate e = estimate_mirror_rotation(parallel, layout, blobs);
    ASSERT_TRUE(e.found) << frame << ": " << e.reason;
    const Vec3 err = e.left_rotation_deg - GetParam();
    worst = std::max(worst, err.head<2>().cwiseAbs().maxCoeff());
    worst_z = std::max(worst_z, std::abs(err.z()));
    mean += e.left_rotation_deg / 20;
    EXPECT_LT(e.rms_row_px, 0.2);
    EXPECT_NEAR(e.distance_mm, t.z(), 30);
  }
  std::printf("left camera turned (%.2f, %.2f, %.2f) deg, 0.05 px noise, 20 frames: worst error about x, y %.4f deg,"
              " about z %.4f deg; error of the 20-frame mean %.4f deg\n", GetParam().x(), GetParam().y(), GetParam().z(),
              worst, worst_z, (mean - GetParam()).norm());
  // x: the rows' common offset; y: the triangle's size; both to a few 0.01 deg from one frame. z: the rows'
  // slope over the TOB's width only (~70 px at 600 mm): 0.05 px of noise is ~0.05 deg, so the live check
  // prints the mean over the frames as well.
  EXPECT_LT(worst, 0.04);
  EXPECT_LT(worst_z, 0.2);
  EXPECT_LT((mean - GetParam()).norm(), 0.03);
}

INSTANTIATE_TEST_SUITE_P(TobMirrorCheck, FromBlobCentres,
                         ::testing::Values(Vec3(0, 0, 0), Vec3(0.2, 0, 0), Vec3(0, 0, -0.5), Vec3(0, 0.4, 0),
                                           Vec3(-1.0, 0.5, 1.5)));

TEST(TobMirrorCheck, OnRenderedComplexImagesThroughTheDetectorsBlobs) {
  // The renderer draws the TOB through the turned left camera; the blob centres come from the image (the
  // detector's segmentation), not from the truth.
  const Vec3 deg(0.3, 0, -0.2);
  const TobLayout layout;
  const PsvsModel truth = misaligned(deg), parallel{PsvsParams{}};
  int found = 0;
  for (int i = 0; i < 8; ++i) {
    const Scene s = make_scene(SceneCondition::Nominal, truth, layout, RenderOptions{}, 19, i);
    cv::Mat img;
    const std::vector<DiscTruth> dt = PsvsRenderer(truth, s.render).render(s.discs, img, 0);
    // Blob centres: the intensity centroid of each bright region (an estimator independent of ours).
    cv::Mat bin, labels, stats, centroids;
    cv::threshold(img, bin, 128, 255, cv::THRESH_BINARY);
    const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids);
    std::vector<std::pair<double, Vec2>> blobs;
    for (int k = 1; k < n; ++k) {
      double m = 0, su = 0, sv = 0;
      const cv::Rect r(stats.at<int>(k, 0) - 3, stats.at<int>(k, 1) - 3, stats.at<int>(k, 2) + 6, stats.at<int>(k, 3) + 6);
      for (int y = r.y; y < r.y + r.height; ++y)
        for (int x = r.x; x < r.x + r.width; ++x) {
          const double w = std::max(0.0, double(img.at<std::uint8_t>(y, x)) - s.render.background_grey - 10);
          m += w, su += w * x, sv += w * y;
        }
      blobs.push_back({m, Vec2(su / m, sv / m)});
    }
    std::sort(blobs.begin(), blobs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<Vec2> px;
    for (const auto& b : blobs) px.push_back(b.second);
    ASSERT_EQ(px.size(), 6u) << "scene " << i;
    const TobMirrorEstimate e = estimate_mirror_rotation(parallel, layout, px);
    ASSERT_TRUE(e.found) << "scene " << i << ": " << e.reason;
    ++found;
    EXPECT_LT((e.left_rotation_deg - deg).norm(), 0.1) << "scene " << i << ": " << e.left_rotation_deg.transpose();
  }
  EXPECT_EQ(found, 8);
}

TEST(TobMirrorCheck, SaysWhyWithoutTheTob) {
  const TobLayout layout;
  const PsvsModel parallel{PsvsParams{}};
  EXPECT_FALSE(estimate_mirror_rotation(parallel, layout, {Vec2(1, 2), Vec2(3, 4)}).found);
  EXPECT_NE(estimate_mirror_rotation(parallel, layout, {Vec2(1, 2)}).reason.find("need 6"), std::string::npos);
  // Six blobs scattered at random: no split is the TOB.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1280), v(0, 1024);
  std::vector<Vec2> junk;
  for (int i = 0; i < 6; ++i) junk.push_back(Vec2(u(rng), v(rng)));
  const TobMirrorEstimate e = estimate_mirror_rotation(parallel, layout, junk);
  EXPECT_FALSE(e.found);
  EXPECT_FALSE(e.reason.empty());
}

}  // namespace
}  // namespace humanpt::calib
