// The detector on rendered complex images: every condition, labels against ground truth, partial views,
// inversion, mask, thresholds, tracking. Scenes come from seeds that the benchmark does not use.
#include <humanpt/detector/segmentation.hpp>
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

using namespace humanpt;

namespace {

constexpr std::uint64_t kTestSeed = 7;

struct Rig {
  PsvsModel model{PsvsParams{}};
  TobLayout layout{};
  DetectorParams params{};
  TobDetector detector() const { return TobDetector(model, layout, params); }
  cv::Mat render(const Scene& s) const {
    cv::Mat img;
    PsvsRenderer(model, s.render).render(s.discs, img, 0);
    return img;
  }
};

double point_error(const SourcePair& p, const Scene& s) {
  return (p.point_mm - s.discs[static_cast<std::size_t>(p.label)].centre_mm).norm();
}

class EveryCondition : public ::testing::TestWithParam<SceneCondition> {};

}  // namespace

TEST_P(EveryCondition, FindsAllThreeSourcesWithTheRightLabels) {
  Rig rig;  // the library default: the adaptive threshold
  auto det = rig.detector();
  for (int i = 0; i < 12; ++i) {
    const Scene s = make_scene(GetParam(), rig.model, rig.layout, RenderOptions{}, kTestSeed, i);
    const Detection d = det.detect(rig.render(s));
    det.reset_tracking();
    ASSERT_TRUE(d.complete()) << to_string(GetParam()) << " scene " << i << ": " << d.error;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(static_cast<int>(d.pairs[static_cast<std::size_t>(k)].label), k);
      // Triangulated points (before the rigid fit): typically 0.05 mm. Dim sources have 3-4x the noise;
      // a speck that touches a disc merges with it and pulls its centre by up to ~0.2 px (known
      // limitation, see docs/detector.md).
      // Saturated discs on a lit region (clipped profiles): up to ~1.1 mm.
      const bool loose = GetParam() == SceneCondition::LowContrast || GetParam() == SceneCondition::Clutter;
      const double bound_mm = GetParam() == SceneCondition::LitBackground ? 1.5 : loose ? 1.0 : 0.5;
      EXPECT_LT(point_error(d.pairs[static_cast<std::size_t>(k)], s), bound_mm) << to_string(GetParam()) << " scene " << i;
    }
    // Specks of 1-3 px and a round specular patch are disc-like and may be kept as blobs; so may 1-4
    // pieces of a lit region's edge that its split leaves (known limitation, docs/detector.md). They
    // must never be paired (checked above).
    if (GetParam() != SceneCondition::Clutter && GetParam() != SceneCondition::Glare &&
        GetParam() != SceneCondition::LitBackground)
      EXPECT_EQ(d.blobs.size(), 6u) << "spurious blobs accepted in scene " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Detector, EveryCondition,
                         ::testing::Values(SceneCondition::Nominal, SceneCondition::Tilt45, SceneCondition::SameRow,
                                           SceneCondition::Border, SceneCondition::LowContrast,
                                           SceneCondition::Clutter, SceneCondition::Defocus,
                                           SceneCondition::Glare, SceneCondition::LitBackground),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Detector, PartialViewNeverInventsASource) {
  Rig rig;
  auto det = rig.detector();
  for (int i = 0; i < 16; ++i) {
    const Scene s = make_scene(SceneCondition::Partial, rig.model, rig.layout, RenderOptions{}, kTestSeed, i);
    const int lit = int(s.lit[0]) + int(s.lit[1]) + int(s.lit[2]);
    const Detection d = det.detect(rig.render(s));
    det.reset_tracking();
    EXPECT_FALSE(d.complete()) << "scene " << i;
    EXPECT_EQ(static_cast<int>(d.pairs.size()), lit) << "scene " << i << ": " << d.error;
    for (const auto& p : d.pairs) {
      // Unlabelled (no history), but each reported point is one of the lit sources.
      double best = 1e9;
      for (int k = 0; k < 3; ++k)
        if (s.lit[static_cast<std::size_t>(k)]) best = std::min(best, (p.point_mm - s.discs[static_cast<std::size_t>(k)].centre_mm).norm());
      EXPECT_LT(best, 0.5) << "scene " << i;
    }
  }
}

TEST(Detector, PartialViewKeepsLabelsFromThePreviousFrame) {
  Rig rig;
  auto det = rig.detector();
  Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 3);
  ASSERT_TRUE(det.detect(rig.render(s)).complete());
  s.discs[0].brightness = 0;  // A disappears
  const Detection d = det.detect(rig.render(s));
  ASSERT_EQ(d.pairs.size(), 2u);
  for (const auto& p : d.pairs) {
    ASSERT_NE(p.label, SourceLabel::Unknown);
    EXPECT_NE(p.label, SourceLabel::A);
    EXPECT_LT(point_error(p, s), 0.5);
  }
}

TEST(Detector, InvertedImageGivesTheSameAnswer) {
  Rig rig;
  const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 5);
  const cv::Mat img = rig.render(s);
  const Detection a = rig.detector().detect(img);
  rig.params.invert = true;
  const cv::Mat inv = 255 - img;
  const Detection b = rig.detector().detect(inv);
  ASSERT_TRUE(a.complete());
  ASSERT_TRUE(b.complete()) << b.error;
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR((a.pairs[k].point_mm - b.pairs[k].point_mm).norm(), 0, 1e-9);
}

TEST(Detector, NoSourcesWithoutInversionOnAnInvertedImage) {
  Rig rig;
  const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 5);
  const cv::Mat inv = 255 - rig.render(s);
  const Detection d = rig.detector().detect(inv);  // everything is "bright": one huge region, rejected
  EXPECT_TRUE(d.pairs.empty());
}

TEST(Detector, MaskHidesOneView) {
  Rig rig;
  const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 2);
  // Mask out the left half of the image around the right view's blobs of source A.
  cv::Mat mask(rig.model.params().image_height, rig.model.params().image_width, CV_8UC1, cv::Scalar(255));
  const auto a = *rig.model.project(s.discs[0].centre_mm);
  cv::circle(mask, cv::Point(int(a.right.x()), int(a.right.y())), 8, cv::Scalar(0), -1);
  const Detection d = TobDetector(rig.model, rig.layout, rig.params, mask).detect(rig.render(s));
  EXPECT_EQ(d.pairs.size(), 2u) << d.error;
}

TEST(Detector, ThresholdModesAgreeOnANominalScene) {
  for (auto mode : {ThresholdMode::Fixed, ThresholdMode::Otsu, ThresholdMode::Adaptive, ThresholdMode::BlockMedian}) {
    Rig rig;
    rig.params.threshold_mode = mode;
    const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 9);
    const Detection d = rig.detector().detect(rig.render(s));
    ASSERT_TRUE(d.complete()) << static_cast<int>(mode) << ": " << d.error;
    for (const auto& p : d.pairs) EXPECT_LT(point_error(p, s), 0.5);
  }
}

TEST(Detector, FixedThresholdLosesDimSourcesThatAdaptiveFinds) {
  Rig rig;
  rig.params.threshold_mode = ThresholdMode::Fixed;
  rig.params.threshold = 120;
  const Scene s = make_scene(SceneCondition::LowContrast, rig.model, rig.layout, RenderOptions{}, kTestSeed, 1);
  const cv::Mat img = rig.render(s);
  EXPECT_FALSE(rig.detector().detect(img).complete());
  rig.params.threshold_mode = ThresholdMode::Adaptive;
  EXPECT_TRUE(rig.detector().detect(img).complete());
}

TEST(Detector, TrackingFollowsAMovingTobAndMatchesTheFullFrame) {
  Rig rig;
  auto tracked = rig.detector();
  Rig full_rig;
  full_rig.params.tracking = false;
  auto full = full_rig.detector();
  Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 4);
  int tracked_frames = 0;
  for (int f = 0; f < 20; ++f) {
    Pose cTg = s.cTg;
    cTg.translation() += Vec3(1.5 * f, -1.0 * f, 2.0 * f);  // a few px per frame
    s.discs = tob_discs(rig.layout, cTg);
    const cv::Mat img = rig.render(s);
    const Detection a = tracked.detect(img), b = full.detect(img);
    ASSERT_TRUE(a.complete()) << "frame " << f << ": " << a.error;
    ASSERT_TRUE(b.complete());
    tracked_frames += a.used_tracking;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR((a.pairs[k].point_mm - b.pairs[k].point_mm).norm(), 0, 1e-9);
  }
  EXPECT_EQ(tracked_frames, 19);  // all but the first frame
}

TEST(Detector, TrackingFallsBackToTheFullFrameAfterAJump) {
  Rig rig;
  auto det = rig.detector();
  const Scene a = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 10);
  const Scene b = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 11);
  ASSERT_TRUE(det.detect(rig.render(a)).complete());
  const Detection d = det.detect(rig.render(b));
  ASSERT_TRUE(d.complete());
  EXPECT_FALSE(d.used_tracking);
  for (const auto& p : d.pairs) EXPECT_LT(point_error(p, b), 0.5);
}

TEST(Detector, WrongImageSizeIsReported) {
  Rig rig;
  const Detection d = rig.detector().detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)));
  EXPECT_FALSE(d.complete());
  EXPECT_NE(d.error.find("640x480"), std::string::npos) << d.error;
}

TEST(Detector, EmptyImageFindsNothing) {
  Rig rig;
  const cv::Mat img(1024, 1280, CV_8UC1, cv::Scalar(20));
  const Detection d = rig.detector().detect(img);
  EXPECT_TRUE(d.blobs.empty());
  EXPECT_EQ(d.error, "no light blobs found");
}

TEST(Segmenter, AutomaticCrossFitsTheSmallestBlob) {
  // 3.5 mm at 1500 mm, tilted 60 deg: 1400 * 3.5 * 0.5 / 1550 = 1.6 px -> the smallest cross, 3.
  EXPECT_EQ(automatic_cross_px(1400, 3.5, 1500, 100, 60), 3);
  // 3.5 mm at 600 mm, frontal: 7.5 px -> 7.
  EXPECT_EQ(automatic_cross_px(1400, 3.5, 600, 100, 0), 7);
  // Large discs close by: capped at the paper's 9x9.
  EXPECT_EQ(automatic_cross_px(1400, 10, 300, 100, 0), 9);
}

TEST(Segmenter, RejectsHotPixelsSpecksAndStreaks) {
  Rig rig;
  RenderOptions ro;
  ro.noise_sigma = 2;
  ro.hot_pixel_count = 200;
  ro.speck_count = 50;
  ro.streaks = {Streak{Vec2(100, 100), Vec2(900, 700), 2.0, 200}, Streak{Vec2(50, 900), Vec2(1200, 905), 1.5, 220}};
  cv::Mat img;
  PsvsRenderer(rig.model, ro).render({}, img, 0);
  Segmenter seg(rig.params, 5);
  std::vector<Blob> blobs;
  SegmentationStats st;
  seg.segment(img, blobs, &st);
  EXPECT_TRUE(blobs.empty()) << blobs.size() << " false blobs";
  EXPECT_GT(st.candidates, 0);
}

// A camera with lens distortion: the renderer draws through the lens and the detector undistorts the
// measured centres, so the points are as good as without a lens. The control (a detector that ignores
// the lens on the same images) shows that the lens matters on these scenes.
// Both blob centre methods: the disc fit works in the raw (distorted) image as the mean does.
class LensDistortion : public ::testing::TestWithParam<CentreMethod> {};

TEST_P(LensDistortion, IsUndoneBeforeTriangulation) {
  PsvsParams with_lens;
  with_lens.distortion = {-0.25, 0.08, 0.0005, -0.0005, 0.0};
  Rig rig;
  rig.params.centre = GetParam();
  rig.model = PsvsModel(with_lens);
  TobDetector lens_aware = rig.detector();
  TobDetector lens_blind(PsvsModel(PsvsParams{}), rig.layout, rig.params);
  std::vector<double> err_aware, err_blind;
  for (int i = 0; i < 12; ++i) {
    const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed + 1, i);
    const cv::Mat img = rig.render(s);
    const Detection a = lens_aware.detect(img), b = lens_blind.detect(img);
    lens_aware.reset_tracking(), lens_blind.reset_tracking();
    ASSERT_TRUE(a.complete()) << "scene " << i << ": " << a.error;
    for (const auto& p : a.pairs) err_aware.push_back(point_error(p, s));
    if (b.complete())
      for (const auto& p : b.pairs) err_blind.push_back(point_error(p, s));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(err_aware), 0.1);
  EXPECT_LT(*std::max_element(err_aware.begin(), err_aware.end()), 0.5);
  if (!err_blind.empty()) EXPECT_GT(median(err_blind), 3 * median(err_aware));
}

INSTANTIATE_TEST_SUITE_P(Detector, LensDistortion, ::testing::Values(CentreMethod::Mean, CentreMethod::DiscFit),
                         [](const auto& info) { return info.param == CentreMethod::Mean ? "Mean" : "DiscFit"; });

// Adaptive thresholds are prepared only around the tracking windows. A TOB that comes 25 mm closer per
// frame grows its blobs by about a pixel a frame; whether a frame is tracked or falls back to the full
// frame, every frame must give the full frame's answer, never a blob cut at an unprepared block.
class AdaptiveTracking : public ::testing::TestWithParam<CentreMethod> {};

TEST_P(AdaptiveTracking, OfAnApproachingTobMatchesTheFullFrame) {
  Rig rig;
  rig.params.threshold_mode = ThresholdMode::Adaptive;
  rig.params.centre = GetParam();
  auto tracked = rig.detector();
  Rig full_rig;
  full_rig.params.threshold_mode = ThresholdMode::Adaptive;
  full_rig.params.centre = GetParam();
  full_rig.params.tracking = false;
  auto full = full_rig.detector();
  Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 5);
  Pose cTg = s.cTg;
  cTg.translation() = Vec3(10, -5, 900);
  int tracked_frames = 0, frames = 0;
  for (int f = 0; cTg.translation().z() - 25 * f > 420; ++f, ++frames) {
    Pose now = cTg;
    now.translation().z() -= 25 * f;
    s.discs = tob_discs(rig.layout, now);
    const cv::Mat img = rig.render(s);
    const Detection a = tracked.detect(img), b = full.detect(img);
    ASSERT_EQ(a.complete(), b.complete()) << "frame " << f;
    if (!b.complete()) continue;
    tracked_frames += a.used_tracking;
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_NEAR((a.pairs[k].point_mm - b.pairs[k].point_mm).norm(), 0, 1e-9) << "frame " << f;
  }
  EXPECT_GT(tracked_frames, frames / 2);  // tracking still does most of the work
}

INSTANTIATE_TEST_SUITE_P(Detector, AdaptiveTracking, ::testing::Values(CentreMethod::Mean, CentreMethod::DiscFit),
                         [](const auto& info) { return info.param == CentreMethod::Mean ? "Mean" : "DiscFit"; });

// The same after a sudden sideways jump of 6-24 mm (14-56 px): the blobs land partly outside their
// tracking windows and their prepared thresholds; each frame must still give the full frame's answer.
TEST(Detector, AdaptiveTrackingAfterAJumpMatchesTheFullFrame) {
  Rig rig;
  rig.params.threshold_mode = ThresholdMode::Adaptive;
  Rig full_rig;
  full_rig.params.threshold_mode = ThresholdMode::Adaptive;
  full_rig.params.tracking = false;
  auto full = full_rig.detector();
  const Scene base = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, kTestSeed, 6);
  for (double jump_mm = 6; jump_mm <= 24; jump_mm += 0.5) {
    auto tracked = rig.detector();
    Scene s = base;
    for (int f = 0; f < 4; ++f) {
      Pose now = base.cTg;
      if (f == 3) now.translation() += Vec3(jump_mm, 0.6 * jump_mm, 0);
      s.discs = tob_discs(rig.layout, now);
      const cv::Mat img = rig.render(s);
      const Detection a = tracked.detect(img), b = full.detect(img);
      ASSERT_EQ(a.complete(), b.complete()) << "jump " << jump_mm << " frame " << f;
      if (!b.complete()) continue;
      for (std::size_t k = 0; k < 3; ++k)
        ASSERT_NEAR((a.pairs[k].point_mm - b.pairs[k].point_mm).norm(), 0, 1e-9) << "jump " << jump_mm << " mm";
    }
  }
}

// A large disc centred on a corner of the 32 px threshold blocks, tracked from a small window inside
// its lower-right quarter: only that quarter's blocks get thresholds, so a fill from there stops at the
// unprepared blocks. Such a blob must be refused, not measured (its centre would be ~7 px off).
TEST(Segmenter, RefusesABlobThatReachesBeyondThePreparedThresholds) {
  Rig rig;
  rig.params.threshold_mode = ThresholdMode::Adaptive;
  RenderOptions ro;
  ro.noise_sigma = 2;
  Disc d;  // right view centre at pixel (640, 512), 32 px across
  d.centre_mm = Vec3(50 + (640 - 636.2) * 650 / 1400, (512 - 509.1) * 650 / 1400, 600);
  d.diameter_mm = 32.0 * 650 / 1400;
  cv::Mat img;
  PsvsRenderer(rig.model, ro).render({d}, img, 0);
  Segmenter seg(rig.params, 5);
  std::vector<Blob> full;
  seg.segment(img, full);
  const auto near_corner = [](const Blob& b) { return (b.centre_px - Vec2(640, 512)).norm() < 1.0; };
  ASSERT_EQ(std::count_if(full.begin(), full.end(), near_corner), 1);
  std::vector<Blob> tracked;
  SegmentationStats st;
  const std::vector<Vec2> hint{Vec2(650, 522)};
  seg.segment_windows(img, {cv::Rect(649, 521, 4, 4)}, tracked, &st, &hint);
  for (const Blob& b : tracked) EXPECT_TRUE(near_corner(b)) << "a cut blob measured at " << b.centre_px.transpose();
  EXPECT_GT(st.rejected_large, 0);
}

namespace humanpt {
namespace {

// The counting median and MAD against std::nth_element on the same samples (sizes 1-200, narrow and
// wide spreads, ties, the extremes 0 and 255).
TEST(MedianMad, EqualsNthElementOnRandomSamples) {
  std::uint64_t state = 12345;
  auto next = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state >> 33);
  };
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t n = 1 + next() % 200;
    const int centre = static_cast<int>(next() % 256), spread = 1 + static_cast<int>(next() % (trial % 3 ? 8 : 300));
    std::vector<std::uint8_t> s(n);
    for (auto& v : s) v = static_cast<std::uint8_t>(std::clamp(centre + static_cast<int>(next() % spread) - spread / 2, 0, 255));
    const MedianMad got = median_and_mad(s.data(), n);
    std::vector<std::uint8_t> sorted = s;
    auto mid = sorted.begin() + n / 2;
    std::nth_element(sorted.begin(), mid, sorted.end());
    const int median = *mid;
    std::vector<int> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = std::abs(int(s[i]) - median);
    std::nth_element(dev.begin(), dev.begin() + n / 2, dev.end());
    ASSERT_EQ(got.median, median) << "trial " << trial << " n " << n;
    ASSERT_EQ(got.mad, dev[n / 2]) << "trial " << trial << " n " << n;
  }
}

}  // namespace
}  // namespace humanpt

namespace humanpt {
namespace {

// A long diagonal streak (a reflection, a cable) 10-45 px from a disc: the streak is refused (it runs
// out of its fill window), and the disc, inside the streak's bounding box but not touching it, must
// still be found. (It was not: the scan skipped every pixel inside the box of any blob grown before.)
TEST(Segmenter, FindsADiscInsideTheBoxOfARefusedStreak) {
  const PsvsModel model{PsvsParams{}};
  DetectorParams p;
  p.threshold_mode = ThresholdMode::Adaptive;
  Segmenter seg(p, 5);
  Disc disc;
  disc.centre_mm = Vec3(20, 10, 600);
  disc.normal = Vec3(0, 0, -1);
  for (const double distance_px : {10.0, 16.0, 25.0, 35.0, 45.0})
    for (const double side : {-1.0, 1.0}) {
      RenderOptions o;
      o.noise_sigma = 2;
      o.blur_sigma_px = 0.5;
      cv::Mat image;
      const PsvsRenderer renderer(model, o);
      const Vec2 c = renderer.render({disc}, image, 1)[0].centre_px.right;
      // Along (1, 1) / sqrt 2, offset across it by the distance.
      const Vec2 along = Vec2(1, 1).normalized(), across(-along.y(), along.x());
      const Vec2 mid = c + side * distance_px * across;
      o.streaks = {Streak{mid - 400 * along, mid + 400 * along, 2.0, 180}};
      PsvsRenderer(model, o).render({disc}, image, 1);
      std::vector<Blob> blobs;
      SegmentationStats st;
      seg.segment(image, blobs, &st);
      double nearest = 1e9;
      for (const Blob& b : blobs) nearest = std::min(nearest, (b.centre_px - c).norm());
      EXPECT_LT(nearest, 0.2) << "streak " << side * distance_px << " px from the disc";
      EXPECT_GT(st.rejected_large, 0) << "the streak must be refused, not taken for a source";
    }
}

}  // namespace
}  // namespace humanpt
