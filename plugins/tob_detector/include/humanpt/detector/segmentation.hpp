#pragma once
// Blob segmentation of a complex image: threshold, mask, inversion, 9x9-cross seeds, propagation in a
// window, sub-pixel centres (paper section 4, steps 2-4). The hot loop reads only every k-th row, where k
// is the cross size: any blob that holds a cross seed has a vertical run of k foreground pixels, so
// a row stride of k cannot miss it. That is what makes a full frame cheaper than a memcpy.
#include <humanpt/detector/detector_params.hpp>
#include <humanpt/features.hpp>

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

namespace humanpt {

/// Why a candidate blob was rejected (for diagnostics and tests).
struct SegmentationStats {
  int candidates = 0;
  int rejected_small = 0;      ///< below min_area_px (specks, hot pixels)
  int rejected_no_seed = 0;    ///< no cross seed fits (thin streaks, noise)
  int rejected_large = 0;      ///< reaches the window border (glare, reflections)
  int rejected_shape = 0;      ///< elongated or sparse (streaks)
  int rejected_border = 0;     ///< cut by the image border (its centre would be biased)
  int split_regions = 0;       ///< adaptive mode: refused regions searched again at a higher level
};

/// Median and median absolute deviation about it of 8-bit samples (n > 0), by counting: exact, the
/// values std::nth_element puts at index n / 2, without reordering anything (the adaptive threshold's
/// background and noise per block).
struct MedianMad {
  int median = 0, mad = 0;
};
MedianMad median_and_mad(const std::uint8_t* samples, std::size_t n);

class Segmenter {
 public:
  /// `cross_px` is the resolved cross size (odd, >= 3).
  Segmenter(const DetectorParams& params, int cross_px, cv::Mat mask = cv::Mat());

  /// Full-frame search. `image` must be CV_8UC1 and continuous rows are not required.
  void segment(const cv::Mat& image, std::vector<Blob>& blobs, SegmentationStats* stats = nullptr);
  /// Search inside the given rectangles only (tracking mode). Blobs are not duplicated across windows.
  /// With `hints` (one predicted blob centre per window), a window whose hint pixel is foreground and
  /// grows into a valid blob is not scanned further: the same blob as a scan would find (the fill does
  /// not depend on its start pixel), without the scan.
  void segment_windows(const cv::Mat& image, const std::vector<cv::Rect>& windows, std::vector<Blob>& blobs,
                       SegmentationStats* stats = nullptr, const std::vector<Vec2>* hints = nullptr);

  int cross_px() const { return cross_; }
  /// New threshold, mode and inversion for the next call (the operator's window).
  void set_segmentation(const SegmentationSettings& s);
  /// The per-block thresholds of the last call (255: not searched).
  void thresholds(ThresholdMap& out) const;
  /// The candidates the last call refused (top-level regions, not the levels of a split), with why.
  const std::vector<RejectedBlob>& last_rejected() const { return rejected_; }
  /// Threshold used in the last call (for the fixed and Otsu modes; an adaptive mode's middle block).
  int last_threshold() const { return last_threshold_; }
  /// Block threshold at pixel (x, y) of the last call, inside the image: a grey level (after inversion)
  /// above it is foreground; 255 where no threshold was prepared (for diagnostics and tests).
  int threshold_at(int x, int y) const { return thr_at(x, y); }

 private:
  struct Run { int y, a, b; };  // foreground pixels a..b of row y
  enum class Grown { Ok, Large, Unprepared, Small, NoSeed, Border, Shape };

  void prepare_thresholds(const cv::Mat& image, const std::vector<cv::Rect>& windows, int reach);
  void scan_rect(const cv::Mat& image, const cv::Rect& r, std::vector<Blob>& blobs, SegmentationStats* st);
  /// Grows the region at (x0, y0) and keeps it when it is a blob; in the adaptive mode a region refused
  /// as too large or not disc-like is searched again at higher levels (split_region). Returns the
  /// number of blobs added.
  int find_at(const cv::Mat& image, int x0, int y0, std::vector<Blob>& blobs, SegmentationStats* st);
  void split_region(const cv::Mat& image, const std::vector<Run>& region, int level, int depth,
                    std::vector<Blob>& blobs, SegmentationStats* st, int& found);
  /// Brightest grey (after inversion) of the last grown region.
  int peak_of_region(const cv::Mat& image) const;
  /// Number of 8-connected groups of the last grown region's pixels above `level`.
  int cores_above(int level, const cv::Mat& image);
  /// Fills from a foreground pixel at the block thresholds (level < 0) or at one grey level.
  Grown grow(const cv::Mat& image, int x0, int y0, Blob& blob, SegmentationStats* st, int level = -1);
  /// Sub-pixel centre; the background ring takes the pixels at or below the blob's level (level < 0:
  /// the block thresholds).
  void measure(const cv::Mat& image, Blob& blob, int level = -1) const;
  int thr_at(int x, int y) const {
    return block_thr_[static_cast<std::size_t>((y >> block_shift_) * blocks_x_ + (x >> block_shift_))];
  }
  inline bool fg(const cv::Mat& image, int x, int y) const;

  DetectorParams p_;
  int cross_;
  cv::Mat mask_;
  int last_threshold_ = 0;
  // Per-block thresholds (one block for the fixed and Otsu modes).
  int block_shift_ = 20, block_ = 1 << 20, blocks_x_ = 1;
  std::vector<std::uint8_t> block_thr_;
  int offset_ = 10;  // adaptive modes: grey levels above the background (the split levels use it too)
  // Per window, the pixels whose thresholds were prepared (block aligned); the current window's.
  std::vector<cv::Rect> prepared_;
  cv::Rect limit_;
  // Scratch buffers of the window propagation, reused across calls (no allocation per frame).
  std::vector<std::uint8_t> visited_;
  std::vector<Run> runs_;
  std::vector<Run> cores_;    // cores_above() scratch
  std::vector<int> parent_;
  // Every region grown in this call, kept or refused: its box and its runs. A pixel is taken when one
  // of those runs holds it; its box alone is not enough (a diagonal streak's box holds discs that do
  // not touch it). Regions grown at the block thresholds (taken_: the scan skips their pixels) apart
  // from those grown at one level by split_region (split_taken_: only a split skips them, so that a
  // source a split left unexplored, at a window's edge, is still found from another region).
  struct Taken {
    cv::Rect box;
    std::size_t first_run, end_run;
  };
  struct TakenSet {
    std::vector<Taken> regions;
    std::vector<Run> runs;
    void clear() { regions.clear(), runs.clear(); }
    /// Whether a run of a region, from regions[first] on, holds (x, y).
    bool holds(int x, int y, std::size_t first = 0) const;
  };
  TakenSet taken_, split_taken_;
  std::vector<RejectedBlob> rejected_;
  bool is_taken(int x, int y) const { return taken_.holds(x, y); }
  // Support mask of the last grown blob (blob dilated by the centroid margin), origin (sup_x_, sup_y_).
  std::vector<std::uint8_t> support_;
  int sup_x_ = 0, sup_y_ = 0, sup_w_ = 0, sup_h_ = 0;
  // Per-row half widths of the ring and disc of measure() (scratch, reused).
  mutable std::vector<double> half_out_, half_in_;
};

/// Cross size that fits the smallest blob expected from the geometry (odd, 3..9).
int automatic_cross_px(double au_px, double source_diameter_mm, double max_range_mm, double b_mm,
                       double max_tilt_deg);

}  // namespace humanpt
