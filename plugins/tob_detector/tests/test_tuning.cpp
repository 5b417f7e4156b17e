// The detector's run-time tuning (DetectorTuning, the operator's window): threshold, mode and invert
// take effect on the next frame; the threshold map reproduces what the segmentation kept; refused
// candidates come with their reason.
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

using namespace humanpt;

namespace {

struct TuningRig {
  PsvsModel model{PsvsParams{}};
  TobLayout layout{};
  DetectorParams params{};
  cv::Mat render(const Scene& s) const {
    cv::Mat img;
    PsvsRenderer(model, s.render).render(s.discs, img, 0);
    return img;
  }
};

TEST(DetectorTuning, ThresholdAndInvertActOnTheNextFrame) {
  TuningRig rig;
  rig.params.threshold_mode = ThresholdMode::Fixed;
  rig.params.threshold = 60;
  TobDetector det(rig.model, rig.layout, rig.params);
  ASSERT_NE(det.tuning(), nullptr);
  const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, 11, 0);
  const cv::Mat img = rig.render(s);
  ASSERT_TRUE(det.detect(img).complete());
  // Inverted, the bright discs are background: what is found is not the TOB.
  SegmentationSettings inv = det.segmentation();
  inv.invert = true;
  ASSERT_EQ(det.set_segmentation(inv), "");
  EXPECT_FALSE(det.detect(img).complete());
  // A threshold above every grey level keeps nothing.
  SegmentationSettings high = det.segmentation();
  high.invert = false;
  high.threshold = 254;
  ASSERT_EQ(det.set_segmentation(high), "");
  const Detection none = det.detect(img);
  EXPECT_TRUE(none.blobs.empty());
  EXPECT_TRUE(none.pairs.empty());
  // Back to the start: the TOB again, on the very next frame (no tracking state left over).
  high.threshold = 60;
  ASSERT_EQ(det.set_segmentation(high), "");
  EXPECT_TRUE(det.detect(img).complete());
  EXPECT_NE(det.set_segmentation({300, ThresholdMode::Fixed, false}), "");
  EXPECT_EQ(det.segmentation().threshold, 60) << "a refused setting changes nothing";
}

TEST(DetectorTuning, ThresholdMapKeepsEveryAcceptedBlob) {
  TuningRig rig;
  for (auto mode : {ThresholdMode::Fixed, ThresholdMode::Adaptive}) {
    rig.params.threshold_mode = mode;
    TobDetector det(rig.model, rig.layout, rig.params);
    const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, 12, 1);
    const cv::Mat img = rig.render(s);
    det.reset_tracking();
    const Detection d = det.detect(img);
    ASSERT_TRUE(d.complete());
    ThresholdMap map;
    det.last_thresholds(map);
    const cv::Mat bin = binarise(img, map);
    // Every accepted blob's centre pixel is foreground in the binary view, and its area is close to
    // the foreground pixels in its box (the same threshold, counted independently).
    for (const Blob& b : d.blobs) {
      const int u = static_cast<int>(std::lround(b.centre_px.x())), v = static_cast<int>(std::lround(b.centre_px.y()));
      EXPECT_EQ(bin.at<std::uint8_t>(v, u), 255) << to_string(mode);
      const int fg = cv::countNonZero(bin(cv::Rect(b.bbox_x, b.bbox_y, b.bbox_w, b.bbox_h)));
      EXPECT_EQ(fg, static_cast<int>(b.area_px)) << to_string(mode);
    }
  }
}

TEST(DetectorTuning, RefusedCandidatesSayWhy) {
  TuningRig rig;
  rig.params.threshold_mode = ThresholdMode::Fixed;
  TobDetector det(rig.model, rig.layout, rig.params);
  const Scene s = make_scene(SceneCondition::Nominal, rig.model, rig.layout, RenderOptions{}, 13, 0);
  cv::Mat img = rig.render(s);
  img.at<std::uint8_t>(100, 100) = 250;  // a hot pixel
  img.at<std::uint8_t>(100, 101) = 250;
  cv::rectangle(img, cv::Rect(300, 900, 120, 3), cv::Scalar(240), cv::FILLED);  // a thin streak
  const Detection d = det.detect(img);
  EXPECT_TRUE(d.complete());
  std::vector<RejectedBlob> rej;
  det.last_rejected(rej);
  bool speck = false, streak = false;
  for (const auto& r : rej) {
    if (r.bbox_x <= 100 && r.bbox_x + r.bbox_w > 100 && r.bbox_y <= 100 && r.bbox_y + r.bbox_h > 100) {
      speck = true;
      EXPECT_NE(r.reason.find("small"), std::string::npos) << r.reason;
    }
    if (r.bbox_y >= 899 && r.bbox_y <= 901 && r.bbox_x < 420) streak = true;
    EXPECT_FALSE(r.reason.empty());
  }
  EXPECT_TRUE(speck);
  EXPECT_TRUE(streak);
}

}  // namespace
