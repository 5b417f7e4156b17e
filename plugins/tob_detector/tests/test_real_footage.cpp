// Real camera footage: ViSP's mire-2 sequence (Debian package visp-images-data, 500 frames, 384x288):
// white dots on a black plate, which sits in front of an over-exposed white board and a lit room. The
// reference is independent of this detector: OpenCV's connected components at Otsu's level of each
// frame, kept when disc-like (area 40-4000 px, bounding box within 4:1 and at least half filled, 3 px
// from the border). Every mode's detection rate of those observations and its centre agreement with
// their grey-weighted centroids are printed; the default mode must keep clearly more than the block
// median (the adaptive mode before issue 11) and the fixed threshold.
#include <humanpt/detector/segmentation.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

using namespace humanpt;

namespace {

// ViSP's convention: VISP_INPUT_IMAGE_PATH holds ViSP-images; else where the Debian package puts it.
std::filesystem::path mire2_folder() {
  if (const char* env = std::getenv("VISP_INPUT_IMAGE_PATH")) return std::filesystem::path(env) / "ViSP-images" / "mire-2";
  return std::filesystem::path(HUMANPT_VISP_IMAGES_DIR) / "mire-2";
}

struct Reference {
  Vec2 centre_px;  ///< grey-weighted centroid of the component
  cv::Rect box;
};

std::vector<Reference> reference_blobs(const cv::Mat& grey) {
  cv::Mat bin, labels, stats, centroids;
  cv::threshold(grey, bin, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S);
  std::vector<Reference> out;
  for (int i = 1; i < n; ++i) {
    const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < 40 || area > 4000 || box.width > 4 * box.height || box.height > 4 * box.width) continue;
    if (area < 0.5 * box.area()) continue;
    if (box.x < 3 || box.y < 3 || box.br().x > grey.cols - 3 || box.br().y > grey.rows - 3) continue;
    // A light source on a dark surround (the plate's dots, wherever the bright board is beside
    // them): the median grey of the 3 px frame around the box is dark.
    const cv::Rect outer(box.x - 3, box.y - 3, box.width + 6, box.height + 6);
    std::vector<std::uint8_t> frame;
    for (int y = outer.y; y < outer.br().y; ++y)
      for (int x = outer.x; x < outer.br().x; ++x)
        if (!box.contains(cv::Point(x, y))) frame.push_back(grey.at<std::uint8_t>(y, x));
    std::nth_element(frame.begin(), frame.begin() + frame.size() / 2, frame.end());
    if (frame[frame.size() / 2] > 60) continue;
    const cv::Mat mask = labels(box) == i;
    const cv::Moments m = cv::moments(grey(box).mul(mask / 255), false);
    out.push_back({Vec2(box.x + m.m10 / m.m00, box.y + m.m01 / m.m00), box});
  }
  return out;
}

struct Score {
  int observations = 0, found = 0;
  std::vector<double> offsets_px;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * double(v.size() - 1) + 0.5)];
}

}  // namespace

TEST(RealFootage, DefaultModeKeepsMoreDotsOfTheMire2SequenceThanTheOldModes) {
  const std::filesystem::path folder = mire2_folder();
  if (!std::filesystem::exists(folder / "image.0001.pgm"))
    GTEST_SKIP() << "SKIPPED: " << folder.string() << " not found (install the Debian package visp-images-data, "
                 << "or set VISP_INPUT_IMAGE_PATH)";
  struct Mode {
    const char* name;
    ThresholdMode mode;
    Score score;
  };
  std::vector<Mode> modes{{"adaptive (default)", ThresholdMode::Adaptive, {}},
                          {"block_median", ThresholdMode::BlockMedian, {}},
                          {"fixed 60", ThresholdMode::Fixed, {}},
                          {"otsu", ThresholdMode::Otsu, {}}};
  int frames = 0;
  for (int f = 1; f <= 500; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "image.%04d.pgm", f);
    const cv::Mat grey = cv::imread((folder / name).string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) continue;
    ++frames;
    const std::vector<Reference> refs = reference_blobs(grey);
    for (Mode& m : modes) {
      DetectorParams p;
      p.threshold_mode = m.mode;
      Segmenter seg(p, 5);
      std::vector<Blob> blobs;
      seg.segment(grey, blobs);
      for (const Reference& r : refs) {
        ++m.score.observations;
        // The same object: the blob's centre inside the component's box and no farther than 1.5 px
        // (plus a tenth of the component's size, for the large disc) from its centroid.
        double best = 1e9;
        for (const Blob& b : blobs)
          if (r.box.contains(cv::Point(int(b.centre_px.x()), int(b.centre_px.y()))))
            best = std::min(best, (b.centre_px - r.centre_px).norm());
        if (best <= 1.5 + 0.1 * std::max(r.box.width, r.box.height)) ++m.score.found, m.score.offsets_px.push_back(best);
      }
    }
  }
  ASSERT_EQ(frames, 500) << "frames missing in " << folder.string();
  std::printf("mire-2, 500 frames, %d reference blob observations:\n", modes[0].score.observations);
  for (const Mode& m : modes)
    std::printf("  %-18s found %5.1f%% (%d missed); centre vs reference centroid median %.3f px, p95 %.3f px\n", m.name,
                100.0 * m.score.found / m.score.observations, m.score.observations - m.score.found,
                quantile(m.score.offsets_px, 0.5), quantile(m.score.offsets_px, 0.95));
  // Measured (docs/detector.md): the default keeps 77% of these observations, the block median 64%,
  // the fixed threshold 49%. Not yet all of them: what loses the rest is not understood yet (see
  // the docs); this asserts the ordering, which the change must keep.
  EXPECT_GT(modes[0].score.found, modes[1].score.found + modes[1].score.observations / 20)
      << "the default should keep clearly more than the block median";
  EXPECT_GT(modes[0].score.found, modes[2].score.found) << "the default should keep more than the fixed threshold";
}
