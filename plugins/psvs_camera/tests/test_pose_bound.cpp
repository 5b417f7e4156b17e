// The Fisher information of the rendered image against the closed form for a blurred disc edge.
#include <humanpt/psvs/pose_bound.hpp>

#include "renderer_test_util.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include <cmath>

namespace humanpt {
namespace {

using test::clean_options;
using test::default_model;
using test::disc_at;

// L = integral of LSF(x)^2 dx for the line spread of a Gaussian blur sigma_b integrated over a 1 px
// pixel: LSF(x) = Phi((x + 0.5) / sigma_b) - Phi((x - 0.5) / sigma_b).
double lsf_energy(double sigma_b) {
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  double sum = 0;
  const double dx = 1e-4;
  for (double x = -6; x <= 6; x += dx) {
    const double l = phi((x + 0.5) / sigma_b) - phi((x - 0.5) / sigma_b);
    sum += l * l * dx;
  }
  return sum;
}

// A disc of radius r px and contrast A whose edge has line spread LSF carries, about its image
// translation, pi r A^2 L per axis, and about its radius 2 pi r A^2 L (the rim moves everywhere).
// For parameters p, q of the disc in C: sum over both views of
// pi r A^2 L (du/dp du/dq + dv/dp dv/dq + 2 dr/dp dr/dq), the geometry from the model's projection.
Eigen::Matrix2d analytic_information(const PsvsModel& model, const Vec3& centre_mm, double diameter_mm,
                                     double sigma_b) {
  const double a = test::kSource, l = lsf_energy(sigma_b), h = 1e-4;
  const double b = model.params().b_mm;
  const RefractionShift s = model.shift();
  const double z_view[2] = {centre_mm.z() + b / 2, centre_mm.z() + b / 2 - s.l_mm};  // right, left
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  for (int v = 0; v < 2; ++v) {
    const double r = model.params().au * 0.5 * diameter_mm / z_view[v];
    Eigen::Matrix<double, 3, 2> d;  // rows du, dv, dr; columns x, z
    for (int k = 0; k < 2; ++k) {
      const Vec3 step = k == 0 ? Vec3(h, 0, 0) : Vec3(0, 0, h);
      const auto plus = model.project(centre_mm + step), minus = model.project(centre_mm - step);
      const Vec2 dp = ((v == 0 ? plus->right : plus->left) - (v == 0 ? minus->right : minus->left)) / (2 * h);
      d(0, k) = dp.x();
      d(1, k) = dp.y();
      d(2, k) = k == 0 ? 0.0 : -r / z_view[v];
    }
    Eigen::Matrix3d weight = Eigen::Vector3d(1, 1, 2).asDiagonal();
    info += kPi * r * a * a * l * d.transpose() * weight * d;
  }
  return info;
}

TEST(ImageInformation, MatchesTheClosedFormOfABlurredDiscAboutLateralPositionAndDepth) {
  const PsvsModel model = default_model();
  for (const double blur : {0.5, 1.0}) {
    RenderOptions o = clean_options();
    o.blur_sigma_px = blur;
    const PsvsRenderer renderer(model, o);
    const Vec3 centre(3, -2, 600);
    const double diameter = 12;  // r about 13 px: the rim's curvature is negligible against the blur
    const SceneOfParams scene = [&](const Eigen::VectorXd& p) {
      return std::vector<Disc>{disc_at(centre + Vec3(p[0], 0, p[1]), 0, 0, diameter)};
    };
    const Eigen::MatrixXd info =
        image_information(renderer, scene, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.02, 0.1));
    const Eigen::Matrix2d expected = analytic_information(model, centre, diameter, blur);
    SCOPED_TRACE("blur " + std::to_string(blur));
    EXPECT_NEAR(info(0, 0), expected(0, 0), 0.03 * expected(0, 0));
    EXPECT_NEAR(info(1, 1), expected(1, 1), 0.03 * expected(1, 1));
    EXPECT_NEAR(info(0, 1), expected(0, 1), 0.03 * std::sqrt(expected(0, 0) * expected(1, 1)));
  }
}

TEST(ImageInformation, AddsOverIndependentSourcesAndIsZeroForAnUnseenParameter) {
  RenderOptions o = clean_options();
  o.blur_sigma_px = 0.5;
  const PsvsRenderer renderer(default_model(), o);
  const Disc a = disc_at(Vec3(-40, 0, 600)), b = disc_at(Vec3(40, 10, 650));
  auto info_of = [&](bool with_a, bool with_b) {
    const SceneOfParams scene = [&](const Eigen::VectorXd& p) {
      std::vector<Disc> d;
      Disc ma = a, mb = b;
      ma.centre_mm.x() += p[0];
      mb.centre_mm.y() += p[1];
      if (with_a) d.push_back(ma);
      if (with_b) d.push_back(mb);
      return d;
    };
    return image_information(renderer, scene, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.02, 0.02));
  };
  const Eigen::MatrixXd both = info_of(true, true), only_a = info_of(true, false), only_b = info_of(false, true);
  EXPECT_GT(only_a(0, 0), 0);
  EXPECT_EQ(only_a(1, 1), 0);  // b is not in the scene: its parameter changes no pixel
  EXPECT_NEAR(both(0, 0), only_a(0, 0), 1e-9 * only_a(0, 0));
  EXPECT_NEAR(both(1, 1), only_b(1, 1), 1e-9 * only_b(1, 1));
  EXPECT_NEAR(both(0, 1), 0, 1e-9 * both(0, 0));  // disjoint pixels
}

TEST(ImageInformation, RejectsStepsThatDoNotMatchTheParameters) {
  const PsvsRenderer renderer(default_model(), clean_options());
  const SceneOfParams scene = [](const Eigen::VectorXd&) { return std::vector<Disc>{}; };
  EXPECT_THROW(image_information(renderer, scene, Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones()),
               std::invalid_argument);
  EXPECT_THROW(image_information(renderer, scene, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 0)),
               std::invalid_argument);
}

TEST(TobPoseInformation, TiltsAreTheWeakDirectionsAndTheBoundFallsWithTheLayoutSize) {
  RenderOptions o = clean_options();
  o.blur_sigma_px = 0.5;
  const PsvsRenderer renderer(default_model(), o);
  TobLayout small;
  TobLayout large = small;
  for (Vec3& s : large.sources_mm) s *= 2;
  const Pose cTg = Pose(Eigen::Translation3d(0, 0, 600));
  const Mat6 crb_small = tob_pose_information(renderer, small, cTg).inverse();
  const Mat6 crb_large = tob_pose_information(renderer, large, cTg).inverse();
  // Facing the camera: the tilts (about u, v) are measured through depth, the in-plane turn (about w)
  // through image positions, so the tilts' bounds are far larger.
  EXPECT_GT(crb_small(3, 3), 20 * crb_small(5, 5));
  EXPECT_GT(crb_small(4, 4), 20 * crb_small(5, 5));
  // Twice the lever arms: the turns' variances fall to a quarter; the tilts' a little further, as
  // perspective (the nearer edge of a tilted triangle looks larger) adds to the depth differences.
  EXPECT_NEAR(crb_large(5, 5), crb_small(5, 5) / 4, 0.05 * crb_small(5, 5) / 4);
  for (int k : {3, 4}) {
    EXPECT_LT(crb_large(k, k), crb_small(k, k) / 4) << k;
    EXPECT_GT(crb_large(k, k), 0.6 * crb_small(k, k) / 4) << k;
  }
  // The image size of a known triangle tells its distance too: the larger one's depth bound is lower.
  EXPECT_LT(crb_large(2, 2), crb_small(2, 2));
}

}  // namespace
}  // namespace humanpt

namespace humanpt {
namespace {

// The expected image is the rendered one before noise and rounding: without noise, render() must be
// render_expected() rounded to 8 bits, pixel for pixel, in both render paths (fast and full frame).
TEST(RenderExpected, RoundsToTheRenderedImageWithoutNoise) {
  for (const bool everywhere : {false, true}) {
    RenderOptions o = test::clean_options();
    o.blur_sigma_px = 0.6;
    o.vignetting = 0.2;
    o.background_gradient = Vec2(0.01, -0.005);
    o.noise_everywhere = everywhere;
    const PsvsRenderer renderer(test::default_model(), o);
    const auto discs = tob_discs(TobLayout{}, Pose(Eigen::Translation3d(12, -7, 640)) * Pose(rot_x(0.3)));
    cv::Mat rendered, rounded;
    renderer.render(discs, rendered, 3);
    renderer.render_expected(discs).convertTo(rounded, CV_8U);
    ASSERT_EQ(rendered.size(), rounded.size());
    EXPECT_EQ(cv::countNonZero(rendered != rounded), 0) << "noise_everywhere " << everywhere;
    // And the discs are in it: the expected image is not just the background.
    EXPECT_GT(cv::countNonZero(rounded > 150), 50);
  }
}

}  // namespace
}  // namespace humanpt
