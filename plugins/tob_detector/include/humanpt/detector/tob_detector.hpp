#pragma once
// The TOB detector: segmentation -> pairing -> triangulation, with a tracking mode that searches only
// windows around the last blobs and falls back to the full frame when it loses them.
#include <humanpt/detector/pairing.hpp>
#include <humanpt/detector/segmentation.hpp>
#include <humanpt/detector_tuning.hpp>
#include <humanpt/interfaces.hpp>

namespace humanpt {

class TobDetector final : public FeatureDetector, public DetectorTuning {
 public:
  /// @throws std::invalid_argument when the mask does not match the image size.
  TobDetector(const PsvsModel& model, const TobLayout& layout, const DetectorParams& params,
              cv::Mat mask = cv::Mat());
  /// From the config's `psvs`, `tob` and `detector` sections. @throws ConfigError / InputError (mask).
  explicit TobDetector(const Config& config);

  Detection detect(const cv::Mat& image) override;
  void reset_tracking() override;
  DetectorTuning* tuning() override { return this; }

  // DetectorTuning: threshold, mode and inversion at run time (the operator's window).
  SegmentationSettings segmentation() const override;
  /// Refuses a threshold outside 0..254. The tracking state is reset: the next frame is searched whole.
  std::string set_segmentation(const SegmentationSettings& s) override;
  void last_thresholds(ThresholdMap& out) const override { seg_.thresholds(out); }
  void last_rejected(std::vector<RejectedBlob>& out) const override { out = seg_.last_rejected(); }

  const Segmenter& segmenter() const { return seg_; }
  const SegmentationStats& last_stats() const { return stats_; }

 private:
  bool try_tracking(const cv::Mat& image, Detection& out);
  void remember(const Detection& d);

  DetectorParams p_;
  PsvsModel model_;
  Segmenter seg_;
  Pairer pairer_;
  SegmentationStats stats_;
  std::vector<Blob> scratch_;
  std::vector<cv::Rect> windows_;  // tracking windows, reused
  std::vector<Vec2> hints_;        // predicted blob centres, one per window
  // Tracking state: last complete detection's blobs (right A,B,C then left A,B,C) and their motion.
  bool have_track_ = false;
  std::array<Blob, 6> last_{};
  std::array<Vec2, 6> motion_px_{};
  std::vector<SourcePair> previous_;
};

}  // namespace humanpt
