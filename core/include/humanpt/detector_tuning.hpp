#pragma once
// Capability of a feature detector whose segmentation the operator may change while the loop runs
// (the operator's window): threshold T, threshold mode, inversion. The host probes for it with
// FeatureDetector::tuning() and calls it only from the loop's thread, between two detect() calls.
#include <humanpt/features.hpp>

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace humanpt {

/// How the foreground threshold is set (docs/detector.md, "Threshold").
enum class ThresholdMode {
  Fixed,        ///< one grey level `threshold` for the whole frame
  Otsu,         ///< Otsu's level of a sparse histogram of the frame
  Adaptive,     ///< per block: the darkest median of its 3x3 blocks + offset; a refused bright region
                ///< is searched again at higher levels for the sources it swallowed (the default)
  BlockMedian,  ///< per block: its own median + offset (the adaptive mode before issue 11; loses a
                ///< source whose block is mostly bright; kept for comparison)
};
/// "fixed", "otsu", "adaptive", "block_median" (the config's words).
const char* to_string(ThresholdMode m);

/// The segmentation settings an operator may change at run time.
struct SegmentationSettings {
  int threshold = 60;  ///< grey level T of the fixed mode, 0..254
  ThresholdMode mode = ThresholdMode::Adaptive;
  bool invert = false;  ///< dark blobs on a bright background
};

/// The thresholds the last detect() used, per square block of the image (for the binary view).
/// A pixel (x, y) is foreground when (grey ^ (invert ? 255 : 0)) > thr[(y / block_px) * blocks_x + x / block_px];
/// 255 marks a block that was not searched (tracking mode searches windows only).
struct ThresholdMap {
  int block_px = 0, blocks_x = 0, blocks_y = 0;
  bool invert = false;
  std::vector<std::uint8_t> thr;
  bool empty() const { return thr.empty(); }
};

/// The binary image the map keeps (255 foreground, 0 background), the size of `grey` (CV_8UC1).
/// An empty map gives an all-zero image.
cv::Mat binarise(const cv::Mat& grey, const ThresholdMap& map);

/// A candidate blob the segmentation refused, and why (image pixels).
struct RejectedBlob {
  int bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;
  double area_px = 0;
  std::string reason;  ///< "too small (speck)", "no 9x9 cross seed", "too large (glare)", ...
};

class DetectorTuning {
 public:
  virtual SegmentationSettings segmentation() const = 0;
  /// Applies new settings; the next detect() searches the whole frame with them.
  /// @return "" when applied, else why they were refused (nothing changed then).
  virtual std::string set_segmentation(const SegmentationSettings& s) = 0;
  /// The thresholds of the last detect().
  virtual void last_thresholds(ThresholdMap& out) const = 0;
  /// The candidates the last detect() refused.
  virtual void last_rejected(std::vector<RejectedBlob>& out) const = 0;

 protected:
  ~DetectorTuning() = default;
};

}  // namespace humanpt
