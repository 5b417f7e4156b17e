// Thresholds of the segmentation: fixed, Otsu, and the two block-background modes; and the adaptive
// mode's second look at a refused bright region (split_region).
#include <humanpt/detector/segmentation.hpp>

#include <algorithm>
#include <cmath>

namespace humanpt {

MedianMad median_and_mad(const std::uint8_t* samples, std::size_t n) {
  std::uint32_t count[256] = {};
  for (std::size_t i = 0; i < n; ++i) ++count[samples[i]];
  // The element at index n / 2 of the sorted samples: the first value with more than n / 2 at or below it.
  const std::size_t rank = n / 2 + 1;
  MedianMad r;
  std::size_t below = 0;
  for (int v = 0; v < 256; ++v)
    if ((below += count[v]) >= rank) { r.median = v; break; }
  // The same rank of |s - median|: widen a band about the median until it holds that many samples.
  std::size_t within = count[r.median];
  for (int d = 0; within < rank; ) {
    ++d;
    if (r.median - d >= 0) within += count[r.median - d];
    if (r.median + d < 256) within += count[r.median + d];
    r.mad = d;
  }
  return r;
}

void Segmenter::prepare_thresholds(const cv::Mat& im, const std::vector<cv::Rect>& windows, int reach) {
  const int flip = p_.invert ? 255 : 0;
  prepared_.assign(windows.size(), cv::Rect(0, 0, im.cols, im.rows));  // one threshold for the frame
  if (p_.threshold_mode == ThresholdMode::Fixed) {
    block_shift_ = 20, block_ = 1 << block_shift_;
    blocks_x_ = 1;
    block_thr_.assign(1, static_cast<std::uint8_t>(std::clamp(p_.threshold, 0, 254)));
  } else if (p_.threshold_mode == ThresholdMode::Otsu) {
    // Otsu on a sparse sample (every 4th pixel of every 4th row): the histogram shape is what matters.
    double hist[256] = {0};
    double n = 0;
    for (int y = 0; y < im.rows; y += 4) {
      const std::uint8_t* row = im.ptr<std::uint8_t>(y);
      for (int x = 0; x < im.cols; x += 4) hist[row[x] ^ flip] += 1, n += 1;
    }
    double sum = 0;
    for (int i = 0; i < 256; ++i) sum += i * hist[i];
    double w0 = 0, sum0 = 0, best = -1;
    int t = 128;
    for (int i = 0; i < 255; ++i) {
      w0 += hist[i];
      sum0 += i * hist[i];
      if (w0 == 0 || w0 == n) continue;
      const double m0 = sum0 / w0, m1 = (sum - sum0) / (n - w0);
      const double between = w0 * (n - w0) * (m0 - m1) * (m0 - m1);
      if (between > best) best = between, t = i;
    }
    block_shift_ = 20, block_ = 1 << block_shift_;
    blocks_x_ = 1;
    block_thr_.assign(1, static_cast<std::uint8_t>(std::clamp(t, 0, 254)));
  } else {
    // Local background per block: median of a sparse sample; the blobs cover a small part of a block.
    // Power-of-two blocks: the per-pixel lookup is then two shifts (a division costs ~25 cycles).
    // The adaptive mode takes the darkest median of the 3x3 blocks around: a source beside a large
    // bright region shares its block with it, whose median then lies above the source (issue 11:
    // 2.6% of the dots of a real sequence lost so); a neighbour block still sees the background.
    const bool darkest = p_.threshold_mode == ThresholdMode::Adaptive;
    block_shift_ = 3;
    while ((2 << block_shift_) <= p_.adaptive_block_px) ++block_shift_;
    block_ = 1 << block_shift_;
    blocks_x_ = (im.cols + block_ - 1) / block_;
    const int blocks_y = (im.rows + block_ - 1) / block_;
    // Only the blocks a search can reach: the windows grown by `reach`. The others stay at 255 (never
    // foreground); a blob that would need one is refused by grow() (prepared_, below), not cut short.
    // Medians are needed one block further in the adaptive mode (the 3x3 neighbourhood).
    std::vector<int> med(static_cast<std::size_t>(blocks_x_) * blocks_y, -1);
    std::vector<std::uint8_t> needed(med.size(), 0), sampled(med.size(), 0);
    const int ring = darkest ? 1 : 0;
    prepared_.clear();
    for (const cv::Rect& w : windows) {
      const int bx0 = std::max(0, (w.x - reach) >> block_shift_), bx1 = std::min(blocks_x_ - 1, (w.x + w.width + reach) >> block_shift_);
      const int by0 = std::max(0, (w.y - reach) >> block_shift_), by1 = std::min(blocks_y - 1, (w.y + w.height + reach) >> block_shift_);
      for (int by = by0; by <= by1; ++by)
        for (int bx = bx0; bx <= bx1; ++bx) needed[static_cast<std::size_t>(by) * blocks_x_ + bx] = 1;
      for (int by = std::max(0, by0 - ring); by <= std::min(blocks_y - 1, by1 + ring); ++by)
        for (int bx = std::max(0, bx0 - ring); bx <= std::min(blocks_x_ - 1, bx1 + ring); ++bx)
          sampled[static_cast<std::size_t>(by) * blocks_x_ + bx] = 1;
      prepared_.emplace_back(bx0 << block_shift_, by0 << block_shift_, (bx1 - bx0 + 1) << block_shift_,
                             (by1 - by0 + 1) << block_shift_);
    }
    std::vector<int> mads;
    std::vector<std::uint8_t> sample;
    for (int by = 0; by < blocks_y; ++by)
      for (int bx = 0; bx < blocks_x_; ++bx) {
        const std::size_t i = static_cast<std::size_t>(by) * blocks_x_ + bx;
        if (!sampled[i]) continue;
        sample.clear();
        const int y1 = std::min(im.rows, (by + 1) * block_), x1 = std::min(im.cols, (bx + 1) * block_);
        for (int y = by * block_ + 1; y < y1; y += 4) {
          const std::uint8_t* row = im.ptr<std::uint8_t>(y);
          for (int x = bx * block_ + 1; x < x1; x += 4) sample.push_back(row[x] ^ flip);
        }
        if (sample.empty()) sample.push_back(im.ptr<std::uint8_t>(by * block_)[bx * block_] ^ flip);
        const MedianMad mm = median_and_mad(sample.data(), sample.size());
        med[i] = mm.median;
        if (needed[i]) mads.push_back(mm.mad);
      }
    int offset = p_.adaptive_offset;
    if (offset <= 0 && !mads.empty()) {
      // Typical noise from the median absolute deviation of all blocks; 1.4826 * MAD = sigma.
      auto mid = mads.begin() + mads.size() / 2;
      std::nth_element(mads.begin(), mid, mads.end());
      offset = std::max(10, static_cast<int>(std::lround(6 * 1.4826 * std::max(1, *mid))));
    }
    offset_ = std::max(1, offset);
    block_thr_.resize(med.size());
    for (int by = 0; by < blocks_y; ++by)
      for (int bx = 0; bx < blocks_x_; ++bx) {
        const std::size_t i = static_cast<std::size_t>(by) * blocks_x_ + bx;
        int background = med[i];
        if (darkest && needed[i])
          for (int ny = std::max(0, by - 1); ny <= std::min(blocks_y - 1, by + 1); ++ny)
            for (int nx = std::max(0, bx - 1); nx <= std::min(blocks_x_ - 1, bx + 1); ++nx)
              background = std::min(background, med[static_cast<std::size_t>(ny) * blocks_x_ + nx]);
        block_thr_[i] = !needed[i] ? 255 : static_cast<std::uint8_t>(std::clamp(background + offset, 0, 254));
      }
  }
  last_threshold_ = block_thr_[block_thr_.size() / 2];
}

int Segmenter::find_at(const cv::Mat& im, int x0, int y0, std::vector<Blob>& blobs, SegmentationStats* st) {
  Blob b;
  const Grown g = grow(im, x0, y0, b, st);
  const bool adaptive = p_.threshold_mode == ThresholdMode::Adaptive;
  // A disc-like region may still be two sources, or a source and a bright patch, joined by their
  // blurred rims: then its pixels above halfway to its peak fall apart.
  if (g == Grown::Ok && !(adaptive && cores_above((thr_at(x0, y0) + peak_of_region(im) + 1) / 2, im) > 1)) {
    measure(im, b);
    blobs.push_back(b);
    return 1;
  }
  // What the operator's window shows on hover: the region's box and why it is no blob.
  auto refuse = [&] {
    const char* why = g == Grown::Ok          ? "two cores (sources joined by their rims)"
                      : g == Grown::Large      ? "too large (glare, reflection): reaches the search window"
                      : g == Grown::Unprepared ? "outside the searched blocks"
                      : g == Grown::Small      ? "too small (speck, hot pixel)"
                      : g == Grown::NoSeed     ? "no cross seed (thin streak, noise)"
                      : g == Grown::Border     ? "cut by the image border"
                                               : "not a disc (elongated or sparse)";
    rejected_.push_back({b.bbox_x, b.bbox_y, b.bbox_w, b.bbox_h, b.area_px, why});
  };
  if (!adaptive || (g != Grown::Ok && g != Grown::Large && g != Grown::Shape)) {
    refuse();
    return 0;
  }
  int found = 0;
  const std::vector<Run> region(runs_.begin(), runs_.end());
  split_region(im, region, thr_at(x0, y0), 0, blobs, st, found);
  if (found == 0 && g != Grown::Ok) refuse();
  if (g == Grown::Ok && found == 0) {  // its parts are no blobs: keep it whole
    runs_ = region;
    grow(im, x0, y0, b, nullptr);  // restores the support of the whole region for measure()
    measure(im, b);
    blobs.push_back(b);
    return 1;
  }
  return found;
}

int Segmenter::peak_of_region(const cv::Mat& im) const {
  const int flip = p_.invert ? 255 : 0;
  int peak = 0;
  for (const Run& r : runs_) {
    const std::uint8_t* row = im.ptr<std::uint8_t>(r.y);
    for (int x = r.a; x <= r.b; ++x) peak = std::max(peak, row[x] ^ flip);
  }
  return peak;
}

int Segmenter::cores_above(int level, const cv::Mat& im) {
  const int flip = p_.invert ? 255 : 0;
  cores_.clear();
  for (const Run& r : runs_) {
    const std::uint8_t* row = im.ptr<std::uint8_t>(r.y);
    for (int x = r.a; x <= r.b; ++x) {
      if ((row[x] ^ flip) <= level) continue;
      const int a = x;
      while (x + 1 <= r.b && (row[x + 1] ^ flip) > level) ++x;
      cores_.push_back({r.y, a, x});
    }
  }
  if (cores_.size() < 2) return static_cast<int>(cores_.size());
  std::sort(cores_.begin(), cores_.end(), [](const Run& p, const Run& q) { return p.y != q.y ? p.y < q.y : p.a < q.a; });
  // Union-find over the runs: 8-connected when on adjacent rows and overlapping by a diagonal.
  parent_.resize(cores_.size());
  for (std::size_t i = 0; i < parent_.size(); ++i) parent_[i] = static_cast<int>(i);
  auto root = [&](int i) {
    while (parent_[static_cast<std::size_t>(i)] != i) i = parent_[static_cast<std::size_t>(i)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(i)])];
    return i;
  };
  int groups = static_cast<int>(cores_.size());
  std::size_t prev = 0;  // first run of the previous row
  for (std::size_t i = 1, row_start = 0; i < cores_.size(); ++i) {
    if (cores_[i].y != cores_[row_start].y) prev = row_start, row_start = i;
    for (std::size_t j = prev; j < row_start; ++j) {
      if (cores_[j].y != cores_[i].y - 1 || cores_[j].a > cores_[i].b + 1 || cores_[j].b < cores_[i].a - 1) continue;
      const int ri = root(static_cast<int>(i)), rj = root(static_cast<int>(j));
      if (ri != rj) parent_[static_cast<std::size_t>(ri)] = rj, --groups;
    }
  }
  return groups;
}

// A region refused at `level` (too large: glare, a lit wall, a source merged with either; or not a disc)
// may hold sources brighter than what joins them to the rest. Searched again at one higher level:
// the lower of halfway to the region's peak (a source and a brighter or saturated patch joined by
// their blurred rims, which lie below both) and the region's median + offset (a source on a lit
// background, which then drops out). What is refused again goes one level higher, up to three levels.
void Segmenter::split_region(const cv::Mat& im, const std::vector<Run>& region, int level, int depth,
                             std::vector<Blob>& blobs, SegmentationStats* st, int& found) {
  constexpr int kMaxDepth = 3;
  const int flip = p_.invert ? 255 : 0;
  std::uint32_t count[256] = {};
  std::size_t n = 0;
  for (const Run& r : region) {
    const std::uint8_t* row = im.ptr<std::uint8_t>(r.y);
    for (int x = r.a; x <= r.b; ++x) ++count[row[x] ^ flip];
    n += static_cast<std::size_t>(r.b - r.a + 1);
  }
  if (n == 0) return;
  int peak = 255, median = 0;
  while (peak > 0 && count[peak] == 0) --peak;
  for (std::size_t below = 0; median < 256; ++median)
    if ((below += count[median]) > n / 2) break;
  int next = (level + peak + 1) / 2;
  if (median + offset_ > level && median + offset_ < next) next = median + offset_;
  if (next <= level || next >= peak || next > 254) return;  // nothing stands out of the region
  if (st) ++st->split_regions;
  // A blob that holds a cross seed spans cross_ rows, so it has pixels on every cross_-th row of the
  // region (as in scan_rect): only those rows are searched for a start.
  const std::size_t first = split_taken_.regions.size();
  const int y_ref = region.front().y;
  for (const Run& r : region) {
    if (((r.y - y_ref) % cross_ + cross_) % cross_ != 0) continue;
    const std::uint8_t* row = im.ptr<std::uint8_t>(r.y);
    const std::uint8_t* mrow = mask_.empty() ? nullptr : mask_.ptr<std::uint8_t>(r.y);
    for (int x = r.a; x <= r.b; ++x) {
      if ((row[x] ^ flip) <= next || (mrow && !mrow[x]) || split_taken_.holds(x, r.y, first)) continue;
      Blob b;
      const Grown g = grow(im, x, r.y, b, st, next);
      if (g == Grown::Ok) {
        // The same source may be reached from two regions (each explores only its own window): keep one.
        const bool seen = std::any_of(blobs.begin(), blobs.end(), [&](const Blob& o) {
          return cv::Rect(b.bbox_x, b.bbox_y, b.bbox_w, b.bbox_h)
                     .contains(cv::Point(int(o.centre_px.x() + 0.5), int(o.centre_px.y() + 0.5)));
        });
        if (seen) continue;
        measure(im, b, next);
        blobs.push_back(b);
        ++found;
      } else if ((g == Grown::Large || g == Grown::Shape) && depth + 1 < kMaxDepth) {
        const std::vector<Run> part(runs_.begin(), runs_.end());
        split_region(im, part, next, depth + 1, blobs, st, found);
      }
    }
  }
}

}  // namespace humanpt
