// A misaligned mirror (the left virtual camera turned about its optical centre): the paper's parallel model
// puts the two views of a source off each other's row and the pairing refuses them; with the rotation that
// calibrate-psvs measures (psvs.left_rotation_deg) the detector pairs and triangulates as on an aligned rig.
// Truth: the renderer draws through the rotated camera and knows every disc centre.
#include <humanpt/detector/tob_detector.hpp>
#include <humanpt/psvs/renderer.hpp>
#include <humanpt/psvs/scenes.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

using namespace humanpt;

namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Outcome {
  int complete = 0;
  std::vector<double> errors_mm;
};

Outcome detect_all(const PsvsModel& truth, const PsvsModel& assumed) {
  const TobLayout layout;
  TobDetector det(assumed, layout, DetectorParams{});
  Outcome o;
  for (int i = 0; i < 12; ++i) {
    const Scene s = make_scene(SceneCondition::Nominal, truth, layout, RenderOptions{}, 11, i);
    cv::Mat img;
    PsvsRenderer(truth, s.render).render(s.discs, img, 0);
    const Detection d = det.detect(img);
    det.reset_tracking();
    if (!d.complete()) continue;
    ++o.complete;
    for (const auto& p : d.pairs)
      o.errors_mm.push_back((p.point_mm - s.discs[static_cast<std::size_t>(p.label)].centre_mm).norm());
  }
  return o;
}

class MisalignedMirror : public ::testing::TestWithParam<Vec3> {};

}  // namespace

TEST_P(MisalignedMirror, IsPairedAndTriangulatedWithTheMeasuredRotation) {
  PsvsParams rotated;
  rotated.left_rotation_deg = GetParam();
  const PsvsModel truth(rotated), parallel(PsvsParams{});
  const Outcome with = detect_all(truth, truth);
  const Outcome without = detect_all(truth, parallel);
  const Outcome aligned = detect_all(parallel, parallel);
  ASSERT_EQ(aligned.complete, 12);
  EXPECT_EQ(with.complete, 12) << "the general two-view model should pair every scene";
  ASSERT_FALSE(with.errors_mm.empty());
  std::printf("left camera turned (%.2f, %.2f, %.2f) deg: with the rotation %d/12 scenes, median point error %.3f mm "
              "(aligned rig %.3f mm); parallel model %d/12 scenes, median error %.3f mm\n", GetParam().x(), GetParam().y(),
              GetParam().z(), with.complete, median(with.errors_mm), median(aligned.errors_mm), without.complete,
              without.errors_mm.empty() ? 0.0 : median(without.errors_mm));
  EXPECT_LT(median(with.errors_mm), 1.5 * median(aligned.errors_mm) + 0.02);
  EXPECT_LT(*std::max_element(with.errors_mm.begin(), with.errors_mm.end()), 0.5);
  // The control: without the rotation these scenes are lost or badly triangulated.
  if (without.complete > 0) EXPECT_GT(median(without.errors_mm), 5 * median(with.errors_mm));
}

// About x: a constant vertical disparity of ~24 px per degree; about z: one that grows across the image;
// about y: no row error at all, but a disparity (depth) error the pairing's layout test sees.
INSTANTIATE_TEST_SUITE_P(Detector, MisalignedMirror,
                         ::testing::Values(Vec3(1.0, 0, 0), Vec3(0, 0, 1.0), Vec3(0, 0.5, 0), Vec3(-0.6, 0.3, 0.8)),
                         [](const auto& info) {
                           return "Case" + std::to_string(info.index);
                         });
