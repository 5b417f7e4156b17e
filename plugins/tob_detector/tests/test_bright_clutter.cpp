// Light sources next to bright light (issue 11): a saturated band or a specular patch beside a disc, a
// lit region behind it. The renderer's truth is the reference; the block-median mode (the adaptive
// threshold before issue 11) is the control that shows each scene reproduces the failure.
#include <humanpt/config.hpp>
#include <humanpt/detector/segmentation.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

using namespace humanpt;

namespace {

constexpr std::uint64_t kTestSeed = 7;  // the benchmark uses 2026

// Distance from `c` to the nearest blob centre (1e9 when there is none).
double nearest_blob_px(const std::vector<Blob>& blobs, const Vec2& c) {
  double best = 1e9;
  for (const Blob& b : blobs) best = std::min(best, (b.centre_px - c).norm());
  return best;
}

// One frontal disc at the image centre region (right view at about (660, 514)), 7.5 px across.
Disc centre_disc() {
  Disc d;
  d.centre_mm = Vec3(20, 2, 600);
  d.normal = Vec3(0, 0, -1);
  return d;
}

RenderOptions noisy() {
  RenderOptions o;
  o.noise_sigma = 2;
  o.blur_sigma_px = 0.5;
  return o;
}

}  // namespace

// Scenes of both bright-clutter conditions: the default mode pairs all three sources in every one; the
// block median loses some in each condition (else the scenes would not test the failure).
TEST(BrightClutter, DefaultModeFindsEverySourceWhereTheBlockMedianLosesSome) {
  const PsvsModel model{PsvsParams{}};
  const TobLayout layout{};
  DetectorParams adaptive, block_median;
  block_median.threshold_mode = ThresholdMode::BlockMedian;
  ASSERT_EQ(adaptive.threshold_mode, ThresholdMode::Adaptive);  // the library default
  for (SceneCondition cond : {SceneCondition::Glare, SceneCondition::LitBackground}) {
    TobDetector det(model, layout, adaptive), old(model, layout, block_median);
    int lost_by_old = 0;
    constexpr int kScenes = 30;
    for (int i = 0; i < kScenes; ++i) {
      const Scene s = make_scene(cond, model, layout, RenderOptions{}, kTestSeed, i);
      cv::Mat img;
      PsvsRenderer(model, s.render).render(s.discs, img, 0);
      det.reset_tracking(), old.reset_tracking();
      const Detection d = det.detect(img);
      ASSERT_TRUE(d.complete()) << to_string(cond) << " scene " << i << ": " << d.error;
      // Saturated discs on a lit region: up to ~1.1 mm (their clipped profile; docs/detector.md).
      const double bound_mm = cond == SceneCondition::LitBackground ? 1.5 : 0.5;
      for (const SourcePair& p : d.pairs)
        EXPECT_LT((p.point_mm - s.discs[static_cast<std::size_t>(p.label)].centre_mm).norm(), bound_mm)
            << to_string(cond) << " scene " << i;
      lost_by_old += !old.detect(img).complete();
    }
    EXPECT_GE(lost_by_old, 2) << to_string(cond) << ": the block median should lose sources here";
    std::printf("%s: block median lost a source in %d of %d scenes, the default in 0\n", to_string(cond),
                lost_by_old, kScenes);
  }
}

// A disc whose edge is 1-3 px from a saturated band 30-120 px wide (the band's side, either way):
// found at its true centre. With a band of 60 px or more, its threshold block is mostly band and the
// block median loses it.
TEST(Segmenter, KeepsADiscBesideASaturatedBand) {
  const PsvsModel model{PsvsParams{}};
  DetectorParams p;
  DetectorParams old = p;
  old.threshold_mode = ThresholdMode::BlockMedian;
  Segmenter seg(p, 5), seg_old(old, 5);
  const Disc disc = centre_disc();
  cv::Mat image;
  const DiscTruth truth = PsvsRenderer(model, noisy()).render({disc}, image, 1)[0];
  const Vec2 c = truth.centre_px.right;
  const double r_px = 1400 * 0.5 * disc.diameter_mm / (disc.centre_mm.z() - model.right_centre().z());
  int old_lost = 0, wide_cases = 0;
  for (double width : {30.0, 60.0, 120.0})
    for (double gap : {1.0, 2.0, 3.0})
      for (double angle_deg : {0.0, 90.0, 200.0, 305.0}) {
        const Vec2 across(std::cos(deg2rad(angle_deg)), std::sin(deg2rad(angle_deg))), along(-across.y(), across.x());
        const Vec2 mid = c + (r_px + gap + width / 2) * across;
        RenderOptions o = noisy();
        o.streaks = {Streak{mid - 200 * along, mid + 200 * along, width, 255}};
        PsvsRenderer(model, o).render({disc}, image, 1);
        std::vector<Blob> blobs;
        seg.segment(image, blobs);
        EXPECT_LT(nearest_blob_px(blobs, c), 0.25) << "band " << width << " px wide, " << gap << " px away at "
                                                   << angle_deg << " deg";
        seg_old.segment(image, blobs);
        if (width >= 60) ++wide_cases, old_lost += nearest_blob_px(blobs, c) > 1.0;
      }
  EXPECT_GE(old_lost, wide_cases / 2) << "the block median should lose most discs beside a wide band";
}

// A disc on a lit region behind it (grey 100-170; the disc saturates): found at its centre; the fixed
// threshold merges it with the region and loses it.
TEST(Segmenter, KeepsADiscOnALitBackground) {
  const PsvsModel model{PsvsParams{}};
  DetectorParams p, fixed;
  fixed.threshold_mode = ThresholdMode::Fixed;
  Segmenter seg(p, 5), seg_fixed(fixed, 5);
  const Disc disc = centre_disc();
  cv::Mat image;
  const Vec2 c = PsvsRenderer(model, noisy()).render({disc}, image, 1)[0].centre_px.right;
  for (double grey : {100.0, 140.0, 170.0})
    for (double offset_px : {-30.0, 0.0, 25.0}) {
      RenderOptions o = noisy();
      Streak lit{c + Vec2(-300, offset_px), c + Vec2(300, offset_px), 100, grey};
      lit.behind_sources = true;
      o.streaks = {lit};
      PsvsRenderer(model, o).render({disc}, image, 1);
      std::vector<Blob> blobs;
      seg.segment(image, blobs);
      EXPECT_LT(nearest_blob_px(blobs, c), 0.25) << "on grey " << grey << ", region axis " << offset_px << " px off";
      seg_fixed.segment(image, blobs);
      EXPECT_GT(nearest_blob_px(blobs, c), 1.0) << "the fixed threshold 60 should merge the disc with grey " << grey;
    }
}

// The renderer: a region behind the sources is under the discs (they add on it and saturate), one in
// front covers what is below without darkening it; `behind` is read from the config.
TEST(Renderer, LitRegionBehindTheSourcesIsUnderTheDiscs) {
  const PsvsModel model{PsvsParams{}};
  const Disc disc = centre_disc();
  RenderOptions o;  // no noise, no blur: exact grey levels
  cv::Mat image;
  const Vec2 c = PsvsRenderer(model, o).render({disc}, image, 0)[0].centre_px.right;
  const cv::Point at(static_cast<int>(std::lround(c.x())), static_cast<int>(std::lround(c.y())));
  ASSERT_EQ(image.at<std::uint8_t>(at), 220);  // background 20 + source 200
  Streak region{c - Vec2(100, 0), c + Vec2(100, 0), 60, 30};
  region.behind_sources = true;
  o.streaks = {region};
  PsvsRenderer(model, o).render({disc}, image, 0);
  EXPECT_EQ(image.at<std::uint8_t>(at), 230);                    // on the region: 30 + 200
  EXPECT_EQ(image.at<std::uint8_t>(at + cv::Point(20, 0)), 30);  // the region itself
  region.grey = 120;
  o.streaks = {region};
  PsvsRenderer(model, o).render({disc}, image, 0);
  EXPECT_EQ(image.at<std::uint8_t>(at), 255);  // saturated
  region.behind_sources = false;               // in front: painted up to 120, never darker
  o.streaks = {region};
  PsvsRenderer(model, o).render({disc}, image, 0);
  EXPECT_EQ(image.at<std::uint8_t>(at), 220);
  EXPECT_EQ(image.at<std::uint8_t>(at + cv::Point(20, 0)), 120);

  const Config cfg = Config::from_string(
      "render:\n  streaks:\n    - {from: [0, 0], to: [9, 9], width_px: 300, grey: 150, behind: true}\n", "t.yaml");
  const RenderOptions read = RenderOptions::from_config(cfg.section("render"));
  ASSERT_EQ(read.streaks.size(), 1u);
  EXPECT_TRUE(read.streaks[0].behind_sources);
  EXPECT_EQ(read.streaks[0].width_px, 300);
}

// The mode names of the config.
TEST(DetectorParams, ReadsEveryThresholdMode) {
  auto mode_of = [](const std::string& name) {
    return DetectorParams::from_config(Config::from_string("detector: {threshold_mode: " + name + "}\n", "t.yaml"))
        .threshold_mode;
  };
  EXPECT_EQ(mode_of("fixed"), ThresholdMode::Fixed);
  EXPECT_EQ(mode_of("otsu"), ThresholdMode::Otsu);
  EXPECT_EQ(mode_of("adaptive"), ThresholdMode::Adaptive);
  EXPECT_EQ(mode_of("block_median"), ThresholdMode::BlockMedian);
  EXPECT_EQ(DetectorParams::from_config(Config::from_string("psvs: {}\n", "t.yaml")).threshold_mode,
            ThresholdMode::Adaptive);
  try {
    mode_of("median");
    FAIL() << "an unknown mode was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("detector.threshold_mode"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("block_median"), std::string::npos) << e.what();
  }
}
