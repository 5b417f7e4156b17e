// The disc-fit centre against the renderer's truth and the Cramer-Rao bound of the same images.
#include <humanpt/config.hpp>
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/detector/disc_fit.hpp>
#include <humanpt/detector/segmentation.hpp>
#include <humanpt/psvs/pose_bound.hpp>
#include <humanpt/psvs/renderer.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace humanpt {
namespace {

constexpr double kZ = 600;

RenderOptions options(double sigma, double blur = 0.5) {
  RenderOptions o;
  o.background_grey = 20;
  o.source_grey = 200;
  o.blur_sigma_px = blur;
  o.noise_sigma = sigma;
  o.noise_everywhere = false;
  return o;
}

// A fronto-parallel disc on the right view's optical axis, moved by (du, dv) px: its image is a
// circle (to 1e-6 px) centred on the projection of its centre.
Disc disc_near_right_axis(const PsvsModel& m, double du, double dv, double diameter_mm = 3.5) {
  const double b = m.params().b_mm, scale = (kZ + b / 2) / m.params().au;
  Disc d;
  d.centre_mm = Vec3(b / 2 + du * scale, dv * scale, kZ);
  d.normal = Vec3(0, 0, -1);
  d.diameter_mm = diameter_mm;
  return d;
}

struct Centres {
  std::vector<Vec2> mean, fit, truth;
};

// Both centre methods on the same rendered frames; only the blob nearest the right-view truth is kept.
Centres measure(const PsvsModel& model, const RenderOptions& o, const std::vector<Disc>& discs_per_frame) {
  const PsvsRenderer renderer(model, o);
  DetectorParams pm, pf;
  pm.threshold_mode = pf.threshold_mode = ThresholdMode::Adaptive;
  pm.centre = CentreMethod::Mean;
  pf.centre = CentreMethod::DiscFit;
  Segmenter mean(pm, 5), fit(pf, 5);
  Centres out;
  cv::Mat image;
  for (std::size_t f = 0; f < discs_per_frame.size(); ++f) {
    const auto truth = renderer.render({discs_per_frame[f]}, image, f + 1);
    const Vec2 t = truth[0].centre_px.right;
    auto nearest = [&](Segmenter& s) {
      std::vector<Blob> blobs;
      s.segment(image, blobs);
      Vec2 best(1e9, 1e9);
      for (const Blob& b : blobs)
        if ((b.centre_px - t).norm() < (best - t).norm()) best = b.centre_px;
      return best;
    };
    out.mean.push_back(nearest(mean));
    out.fit.push_back(nearest(fit));
    out.truth.push_back(t);
  }
  return out;
}

TEST(DiscFit, FindsTheCentreOfANoiseFreeDiscAtAnySubPixelPhase) {
  const PsvsModel model{PsvsParams{}};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> phase(-1, 1);
  std::vector<Disc> discs;
  for (int i = 0; i < 40; ++i) discs.push_back(disc_near_right_axis(model, phase(rng), phase(rng)));
  for (const double blur : {0.5, 1.0}) {
    const Centres c = measure(model, options(0, blur), discs);
    double worst = 0;
    for (std::size_t i = 0; i < c.fit.size(); ++i) worst = std::max(worst, (c.fit[i] - c.truth[i]).norm());
    // The 8-bit rounding alone moves a centre by about 1e-3 px.
    EXPECT_LT(worst, 0.004) << "blur " << blur;
  }
}

TEST(DiscFit, ReachesTheCramerRaoBoundWhereTheMeanDoesNot) {
  const PsvsModel model{PsvsParams{}};
  const double sigma = 2;
  const Disc disc = disc_near_right_axis(model, 0.3, -0.2);
  const Centres c = measure(model, options(sigma), std::vector<Disc>(400, disc));
  // The bound on the right view's image position, from the renderer's own expected image: the disc
  // moved along x and y (mm) at the right view's scale; the left view's blob is far away, so the
  // information is the right blob's.
  const PsvsRenderer renderer(model, options(0));
  const double px_per_mm = model.params().au / (kZ + model.params().b_mm / 2);
  const SceneOfParams scene = [&](const Eigen::VectorXd& p) {
    Disc d = disc;
    d.centre_mm += Vec3(p[0], p[1], 0);
    return std::vector<Disc>{d};
  };
  const Eigen::MatrixXd info = image_information(renderer, scene, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.02, 0.02));
  // Both views' blobs are in `info`; half of it is the right one's (the two are the same disc).
  const Eigen::Matrix2d crb_px = (0.5 * info).inverse() * (sigma * sigma + 1.0 / 12) * px_per_mm * px_per_mm;
  auto sd = [](const std::vector<Vec2>& v, int axis) {
    double m = 0, ss = 0;
    for (const Vec2& p : v) m += p[axis] / v.size();
    for (const Vec2& p : v) ss += (p[axis] - m) * (p[axis] - m);
    return std::sqrt(ss / (v.size() - 1));
  };
  for (int axis = 0; axis < 2; ++axis) {
    const double bound = std::sqrt(crb_px(axis, axis));
    SCOPED_TRACE("axis " + std::to_string(axis) + ", bound " + std::to_string(bound) + " px");
    // 400 frames: the SD's own sampling error is 3.5 %.
    EXPECT_LT(sd(c.fit, axis), 1.15 * bound);
    EXPECT_GT(sd(c.fit, axis), 0.85 * bound);  // below the bound would mean the noise is not what we think
    EXPECT_GT(sd(c.mean, axis), 1.3 * bound);  // the gain is real: the mean weighs the flat inside too
  }
}

TEST(DiscFit, RefusesWhatItCannotFitAndKeepsTheStart) {
  cv::Mat image(64, 64, CV_8UC1, cv::Scalar(20));
  cv::circle(image, {2, 30}, 6, cv::Scalar(200), -1);  // cut by the left border
  DiscFitStart start;
  start.centre_px = Vec2(2, 30);
  start.radius_px = 6;
  start.amplitude = 180;
  const DiscFit cut = fit_disc(image, false, PlaneBackground{Vec2(2, 30), 20, 0, 0}, start);
  EXPECT_FALSE(cut.ok);
  EXPECT_EQ(cut.centre_px, start.centre_px);
  start.centre_px = Vec2(32, 32);
  start.radius_px = 0.8;  // too small to tell radius, blur and grey apart
  EXPECT_FALSE(fit_disc(image, false, PlaneBackground{Vec2(32, 32), 20, 0, 0}, start).ok);
  // Nothing there: the fit runs off (amplitude or radius out of bounds) instead of inventing a disc.
  start.radius_px = 5;
  EXPECT_FALSE(fit_disc(image, false, PlaneBackground{Vec2(32, 32), 20, 0, 0}, start).ok);
}

TEST(DiscFit, ConfigChoosesTheCentreAndNamesABadValue) {
  EXPECT_EQ(DetectorParams::from_config(Config::from_string("detector: {centre: mean}")).centre, CentreMethod::Mean);
  EXPECT_EQ(DetectorParams::from_config(Config::from_string("detector: {centre: disc_fit}")).centre,
            CentreMethod::DiscFit);
  EXPECT_EQ(DetectorParams::from_config(Config::from_string("detector: {}")).centre, CentreMethod::Mean);
  try {
    DetectorParams::from_config(Config::from_string("detector: {centre: median}", "cell.yaml"));
    FAIL() << "expected a ConfigError";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("centre"), std::string::npos) << what;
    EXPECT_NE(what.find("median"), std::string::npos) << what;
    EXPECT_NE(what.find("cell.yaml"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace humanpt
