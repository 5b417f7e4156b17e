#include <humanpt/detector/segmentation.hpp>

#include <humanpt/detector/disc_fit.hpp>

#include <emmintrin.h>

#include <algorithm>
#include <cmath>

namespace humanpt {
namespace {
// floor/ceil to int without a libm call (baseline x86-64 has no SSE4.1 rounding instruction).
inline int ifloor(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}
inline int iceil(double v) {
  const int i = static_cast<int>(v);
  return i + (v > i);
}
// out[k] = sqrt(max(0, r2 - (y0 + k - cy)^2)) for k < n, two rows per instruction. Done for all rows
// before the pixel loops: one row's square root then no longer waits for the previous row's pixels
// (the latency of the square roots was most of measure() on small blobs). Bit-identical to std::sqrt.
inline void row_half_widths(double r2, double cy, int y0, int n, double* out) {
  int k = 0;
  for (; k + 1 < n; k += 2) {
    const __m128d dy = _mm_sub_pd(_mm_set_pd(y0 + k + 1, y0 + k), _mm_set1_pd(cy));
    const __m128d h2 = _mm_max_pd(_mm_sub_pd(_mm_set1_pd(r2), _mm_mul_pd(dy, dy)), _mm_setzero_pd());
    _mm_storeu_pd(out + k, _mm_sqrt_pd(h2));
  }
  for (; k < n; ++k) {
    const double dy = y0 + k - cy;
    out[k] = std::sqrt(std::max(0.0, r2 - dy * dy));
  }
}

// Integer moments of selected pixels over a 2D region, coordinates (xi, yi) about a reference pixel:
// n, sums of xi, yi, xi^2, xi yi, yi^2, v, v xi, v yi. Kept in SSE2 lanes (16-bit products summed in
// pairs into 32 bits, exact) and reduced at the end (and every 64 rows).
class Moments {
 public:
  long n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0, v = 0, vx = 0, vy = 0;

  /// Adds the pixels x of [a, b] outside [ea, eb] (empty when ea > eb) of one row, with v = row[x] ^
  /// flip, keeping only v <= thr[x >> shift] (when thr is given: not another blob's pixel) and sup[x]
  /// != 0 (when sup is given: the blob's support). 16 pixels per step; pixel by pixel where 16 bytes
  /// would pass the row's end or a threshold block boundary. `sup` must be readable 15 bytes past b.
  void add_row(const std::uint8_t* row, int cols, int a, int b, int ea, int eb, int ix, int yi, int flip,
               const std::uint8_t* thr, int shift, const std::uint8_t* sup) {
    const __m128i zero = _mm_setzero_si128();
    const __m128i ramp = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m128i vflip = _mm_set1_epi8(static_cast<char>(flip));
    // 16-bit inputs, 32-bit products: coordinates up to 32767, and a reduce every 64 rows keeps every
    // lane far from overflow even for the largest configurable blob (max_blob_px 256).
    if (++rows_ > 64) reduce();
    const __m128i y16 = _mm_set1_epi16(static_cast<short>(yi));
    for (int x0 = a; x0 <= b; x0 += 16) {
      const bool one_block = !thr || (x0 >> shift) == ((x0 + 15) >> shift);
      if (x0 + 16 > cols || !one_block) {
        for (int xp = x0; xp <= std::min(b, x0 + 15); ++xp) {
          if (xp >= ea && xp <= eb) continue;
          const int val = row[xp] ^ flip;
          if ((thr && val > thr[xp >> shift]) || (sup && !sup[xp])) continue;
          const long xi = xp - ix;
          n += 1, x += xi, y += yi, xx += xi * xi, xy += xi * yi, yy += long(yi) * yi;
          v += val, vx += val * xi, vy += long(val) * yi;
        }
        continue;
      }
      auto in = [&](int lo, int hi) {  // bytes k with lo <= x0 + k <= hi
        const int l = std::clamp(lo - x0, -1, 16), h = std::clamp(hi - x0, -1, 16);
        return _mm_and_si128(_mm_cmpgt_epi8(ramp, _mm_set1_epi8(static_cast<char>(l - 1))),
                             _mm_cmpgt_epi8(_mm_set1_epi8(static_cast<char>(h + 1)), ramp));
      };
      __m128i sel = in(a, b);
      if (ea <= eb) sel = _mm_andnot_si128(in(ea, eb), sel);
      const __m128i px = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x0)), vflip);
      if (thr) {
        const __m128i t = _mm_set1_epi8(static_cast<char>(thr[x0 >> shift]));
        sel = _mm_and_si128(sel, _mm_cmpeq_epi8(_mm_max_epu8(px, t), t));  // v <= t, unsigned
      }
      if (sup)
        sel = _mm_andnot_si128(_mm_cmpeq_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(sup + x0)), zero), sel);
      const __m128i vs = _mm_and_si128(px, sel);
      const __m128i xlo = _mm_add_epi16(_mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), _mm_set1_epi16(static_cast<short>(x0 - ix)));
      const __m128i xhi = _mm_add_epi16(xlo, _mm_set1_epi16(8));
      for (int half = 0; half < 2; ++half) {
        const __m128i m16 = half ? _mm_unpackhi_epi8(sel, sel) : _mm_unpacklo_epi8(sel, sel);  // 0 or -1
        const __m128i one16 = _mm_srli_epi16(m16, 15);                                          // 0 or 1
        const __m128i x16 = _mm_and_si128(half ? xhi : xlo, m16);
        const __m128i v16 = half ? _mm_unpackhi_epi8(vs, zero) : _mm_unpacklo_epi8(vs, zero);
        const __m128i ones = _mm_set1_epi16(1);
        acc_[0] = _mm_add_epi32(acc_[0], _mm_madd_epi16(one16, ones));
        acc_[1] = _mm_add_epi32(acc_[1], _mm_madd_epi16(x16, ones));
        acc_[2] = _mm_add_epi32(acc_[2], _mm_madd_epi16(one16, y16));
        acc_[3] = _mm_add_epi32(acc_[3], _mm_madd_epi16(x16, x16));
        acc_[4] = _mm_add_epi32(acc_[4], _mm_madd_epi16(x16, y16));
        acc_[5] = _mm_add_epi32(acc_[5], _mm_madd_epi16(_mm_and_si128(y16, m16), y16));
        acc_[6] = _mm_add_epi32(acc_[6], _mm_madd_epi16(v16, ones));
        acc_[7] = _mm_add_epi32(acc_[7], _mm_madd_epi16(v16, x16));
        acc_[8] = _mm_add_epi32(acc_[8], _mm_madd_epi16(v16, y16));
      }
    }
  }

  /// Adds the lanes into the scalar sums (once, after the last row).
  void reduce() {
    long* out[9] = {&n, &x, &y, &xx, &xy, &yy, &v, &vx, &vy};
    for (int k = 0; k < 9; ++k) {
      alignas(16) int lane[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(lane), acc_[k]);
      *out[k] += long(lane[0]) + lane[1] + lane[2] + lane[3];
      acc_[k] = _mm_setzero_si128();
    }
    rows_ = 0;
  }

 private:
  __m128i acc_[9] = {};
  int rows_ = 0;
};
}  // namespace

int automatic_cross_px(double au_px, double source_diameter_mm, double max_range_mm, double b_mm,
                       double max_tilt_deg) {
  // Smallest expected blob: the far end of the range, foreshortened by the largest tilt.
  const double d_px = au_px * source_diameter_mm * std::cos(deg2rad(max_tilt_deg)) / (max_range_mm + b_mm / 2);
  int cross = static_cast<int>(std::floor(d_px));
  if (cross % 2 == 0) --cross;
  return std::clamp(cross, 3, 9);
}

Segmenter::Segmenter(const DetectorParams& params, int cross_px, cv::Mat mask)
    : p_(params), cross_(cross_px), mask_(std::move(mask)) {
  const int w = 2 * p_.max_blob_px + 1;
  visited_.assign(static_cast<std::size_t>(w) * w, 0);
  runs_.reserve(static_cast<std::size_t>(w) * 4);
}

inline bool Segmenter::fg(const cv::Mat& im, int x, int y) const {
  int v = im.ptr<std::uint8_t>(y)[x];
  if (p_.invert) v = 255 - v;
  if (v <= thr_at(x, y)) return false;
  return mask_.empty() || mask_.ptr<std::uint8_t>(y)[x] != 0;
}

void Segmenter::segment(const cv::Mat& image, std::vector<Blob>& blobs, SegmentationStats* st) {
  segment_windows(image, {cv::Rect(0, 0, image.cols, image.rows)}, blobs, st);
}

void Segmenter::segment_windows(const cv::Mat& image, const std::vector<cv::Rect>& windows,
                                std::vector<Blob>& blobs, SegmentationStats* st, const std::vector<Vec2>* hints) {
  blobs.clear();
  rejected_.clear();
  taken_.clear();
  split_taken_.clear();
  if (st) *st = SegmentationStats{};
  if (image.empty() || image.type() != CV_8UC1) return;
  // Tracking windows (with hints) hold their blob with a margin: thresholds are needed only as far as
  // the fill and the background ring reach from it. A full search may fill up to max_blob_px.
  const int reach = hints ? p_.centroid_margin_px + 8 : p_.max_blob_px + 16;
  prepare_thresholds(image, windows, reach);
  const cv::Rect frame(0, 0, image.cols, image.rows);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const cv::Rect w = windows[i] & frame;
    limit_ = i < prepared_.size() ? prepared_[i] : frame;
    if (hints && i < hints->size()) {
      const cv::Point at(static_cast<int>(std::lround((*hints)[i].x())), static_cast<int>(std::lround((*hints)[i].y())));
      if (!is_taken(at.x, at.y) && w.contains(at) && fg(image, at.x, at.y) && find_at(image, at.x, at.y, blobs, st) > 0)
        continue;
    }
    scan_rect(image, w, blobs, st);
  }
}

void Segmenter::set_segmentation(const SegmentationSettings& s) {
  p_.threshold = s.threshold;
  p_.threshold_mode = s.mode;
  p_.invert = s.invert;
}

void Segmenter::thresholds(ThresholdMap& out) const {
  out.invert = p_.invert;
  out.thr = block_thr_;
  if (block_thr_.size() == 1) {  // one level for the frame: one block that covers it
    out.block_px = 1 << 20, out.blocks_x = 1, out.blocks_y = 1;
    return;
  }
  out.block_px = block_;
  out.blocks_x = blocks_x_;
  out.blocks_y = blocks_x_ > 0 ? static_cast<int>(block_thr_.size()) / blocks_x_ : 0;
}

bool Segmenter::TakenSet::holds(int x, int y, std::size_t first) const {
  for (std::size_t i = first; i < regions.size(); ++i) {
    const Taken& t = regions[i];
    if (!t.box.contains(cv::Point(x, y))) continue;
    for (std::size_t r = t.first_run; r < t.end_run; ++r)
      if (runs[r].y == y && runs[r].a <= x && x <= runs[r].b) return true;
  }
  return false;
}

void Segmenter::scan_rect(const cv::Mat& im, const cv::Rect& r, std::vector<Blob>& blobs, SegmentationStats* st) {
  if (r.empty()) return;
  const __m128i flip = _mm_set1_epi8(p_.invert ? static_cast<char>(0xFF) : 0);
  const int x_end = r.x + r.width;
  for (int y = r.y + cross_ / 2; y < r.y + r.height; y += cross_) {
    const std::uint8_t* row = im.ptr<std::uint8_t>(y);
    const std::uint8_t* mrow = mask_.empty() ? nullptr : mask_.ptr<std::uint8_t>(y);
    int x = r.x;
    while (x < x_end) {
      // One threshold per block segment, so the inner loop is a branch-free 16-byte compare.
      const int seg_end = std::min(x_end, ((x >> block_shift_) + 1) << block_shift_);
      const __m128i t1 = _mm_set1_epi8(static_cast<char>(thr_at(x, y) + 1));
      auto any_fg = [&](int at) {  // 16 pixels from `at`: foreground bits
        const __m128i v = _mm_xor_si128(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + at)), flip);
        return _mm_cmpeq_epi8(_mm_max_epu8(v, t1), v);
      };
      for (; x < seg_end; x += 16) {
        // Most of a frame is background: test 64 pixels with one branch and skip them together.
        while (x + 64 <= seg_end) {
          const __m128i m = _mm_or_si128(_mm_or_si128(any_fg(x), any_fg(x + 16)), _mm_or_si128(any_fg(x + 32), any_fg(x + 48)));
          if (_mm_movemask_epi8(m)) break;
          x += 64;
        }
        if (x >= seg_end) break;
        unsigned bits;
        if (x + 16 <= im.cols) {  // the bytes exist; bits past seg_end are masked off
          bits = static_cast<unsigned>(_mm_movemask_epi8(any_fg(x)));
          if (seg_end - x < 16) bits &= (1u << (seg_end - x)) - 1;
          if (!bits) continue;
        } else {
          bits = 0;
          for (int i = 0; x + i < seg_end; ++i) bits |= static_cast<unsigned>(((row[x + i] ^ (p_.invert ? 255 : 0)) > thr_at(x + i, y))) << i;
          if (!bits) continue;
        }
        while (bits) {
          const int px = x + __builtin_ctz(bits);
          bits &= bits - 1;
          if (px >= seg_end) break;
          if (mrow && !mrow[px]) continue;
          if (is_taken(px, y)) continue;
          find_at(im, px, y, blobs, st);
        }
      }
      x = seg_end;
    }
  }
}

Segmenter::Grown Segmenter::grow(const cv::Mat& im, int x0, int y0, Blob& blob, SegmentationStats* st, int level) {
  if (st) ++st->candidates;
  // Row-run flood fill (8-connected) inside a window of 2M+1 px around the hit: each pixel is tested
  // about once, and no per-pixel division is needed to walk the window.
  const int M = p_.max_blob_px, W = 2 * M + 1;
  const int wx = x0 - M, wy = y0 - M;  // window origin (may lie outside the image)
  const int xlo = std::max(wx + 1, 0), xhi = std::min(wx + W - 2, im.cols - 1);
  const int ylo = std::max(wy + 1, 0), yhi = std::min(wy + W - 2, im.rows - 1);
  auto vis = [&](int x, int y) -> std::uint8_t& { return visited_[static_cast<std::size_t>((y - wy) * W + (x - wx))]; };
  const int flip = p_.invert ? 255 : 0;
  runs_.clear();
  // Row pointers once per row; the per-pixel test is then a xor, a compare and a table lookup.
  struct RowView {
    const std::uint8_t* grey;
    const std::uint8_t* mask;
    std::uint8_t* seen;
    const std::uint8_t* thr;
  };
  // One grey level: a one-entry table that every x maps to (x >> 30 is 0 for any image column).
  const std::uint8_t one_level = static_cast<std::uint8_t>(std::clamp(level, 0, 255));
  const int shift = level < 0 ? block_shift_ : 30;
  auto row_view = [&](int y) {
    return RowView{im.ptr<std::uint8_t>(y), mask_.empty() ? nullptr : mask_.ptr<std::uint8_t>(y), &vis(wx, y) - wx,
                   level < 0 ? block_thr_.data() + static_cast<std::size_t>((y >> block_shift_) * blocks_x_)
                             : &one_level};
  };
  auto is_fg = [&](const RowView& r, int x) {
    return (r.grey[x] ^ flip) > r.thr[x >> shift] && (!r.mask || r.mask[x]);
  };
  // Extends a run from a foreground pixel, marks it, and records it; returns its last pixel.
  auto add_run = [&](const RowView& r, int x, int y) {
    int a = x, b = x;
    r.seen[x] = 1;
    while (a - 1 >= xlo && !r.seen[a - 1] && is_fg(r, a - 1)) r.seen[--a] = 1;
    while (b + 1 <= xhi && !r.seen[b + 1] && is_fg(r, b + 1)) r.seen[++b] = 1;
    runs_.push_back({y, a, b});
    return b;
  };
  add_run(row_view(y0), x0, y0);
  for (std::size_t k = 0; k < runs_.size(); ++k) {
    const Run run = runs_[k];
    for (int ny = run.y - 1; ny <= run.y + 1; ny += 2) {
      if (ny < ylo || ny > yhi) continue;
      const RowView r = row_view(ny);
      for (int x = std::max(run.a - 1, xlo); x <= std::min(run.b + 1, xhi); ++x)
        if (!r.seen[x] && is_fg(r, x)) x = add_run(r, x, ny);
    }
  }
  int minx = x0, maxx = x0, miny = y0, maxy = y0;
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (const Run& r : runs_) {
    minx = std::min(minx, r.a), maxx = std::max(maxx, r.b), miny = std::min(miny, r.y), maxy = std::max(maxy, r.y);
    const double len = r.b - r.a + 1, sum_x = 0.5 * (r.a + r.b) * len;
    const double sum_xx = (double(r.b) * (r.b + 1) * (2 * r.b + 1) - double(r.a - 1) * r.a * (2 * r.a - 1)) / 6;
    n += len, sx += sum_x, sy += r.y * len, sxx += sum_xx, syy += double(r.y) * r.y * len, sxy += r.y * sum_x;
  }
  // A blob pixel next to the window's edge may continue beyond it; one on the image border is cut.
  const bool hits_window = minx <= wx + 1 || maxx >= wx + W - 2 || miny <= wy + 1 || maxy >= wy + W - 2;
  const bool hits_image = minx == 0 || miny == 0 || maxx == im.cols - 1 || maxy == im.rows - 1;
  blob.bbox_x = minx, blob.bbox_y = miny, blob.bbox_w = maxx - minx + 1, blob.bbox_h = maxy - miny + 1;
  blob.area_px = n;
  TakenSet& taken = level < 0 ? taken_ : split_taken_;
  taken.regions.push_back({cv::Rect(minx, miny, blob.bbox_w, blob.bbox_h), taken.runs.size(), taken.runs.size() + runs_.size()});
  taken.runs.insert(taken.runs.end(), runs_.begin(), runs_.end());

  // Cross seed: the centre pixel and both arms, all foreground of this blob.
  const int h = cross_ / 2;
  auto in_blob = [&](int x, int y) { return x >= xlo && y >= ylo && x <= xhi && y <= yhi && vis(x, y); };
  bool seed = false;
  for (std::size_t r = 0; r < runs_.size() && !seed; ++r) {
    const Run& run = runs_[r];
    if (run.b - run.a + 1 < cross_) continue;  // the horizontal arm must fit in the run
    for (int x = run.a + h; x <= run.b - h && !seed; ++x) {
      bool ok = true;
      for (int k = 1; k <= h && ok; ++k) ok = in_blob(x, run.y - k) && in_blob(x, run.y + k);
      seed = ok;
    }
  }
  for (const Run& r : runs_) std::fill(&vis(r.a, r.y), &vis(r.a, r.y) + (r.b - r.a + 1), std::uint8_t{0});

  auto reject = [&](int SegmentationStats::*counter, Grown why) {
    if (st) ++(st->*counter);
    return why;
  };
  if (hits_window) return reject(&SegmentationStats::rejected_large, Grown::Large);
  // The blob and its background ring must lie where thresholds were prepared (adaptive modes), or the
  // fill may have stopped at an unprepared block and the ring read none: refuse rather than measure.
  // (A fill at one grey level reads no block threshold.)
  const int ring = p_.centroid_margin_px + 4;
  const cv::Rect needs = cv::Rect(cv::Point(minx - ring, miny - ring), cv::Point(maxx + ring + 1, maxy + ring + 1)) &
                         cv::Rect(0, 0, im.cols, im.rows);
  if (level < 0 && (needs & limit_) != needs) return reject(&SegmentationStats::rejected_large, Grown::Unprepared);
  if (blob.area_px < p_.min_area_px) return reject(&SegmentationStats::rejected_small, Grown::Small);
  if (!seed) return reject(&SegmentationStats::rejected_no_seed, Grown::NoSeed);
  // A blob cut by the image border has a biased centre: better no measurement than a wrong one.
  if (hits_image) return reject(&SegmentationStats::rejected_border, Grown::Border);
  const double cxx = sxx / n - (sx / n) * (sx / n), cyy = syy / n - (sy / n) * (sy / n);
  const double cxy = sxy / n - (sx / n) * (sy / n);
  const double tr = cxx + cyy, det = cxx * cyy - cxy * cxy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = std::max(tr / 2 - disc, 1e-6);
  const double fill = n / (double(blob.bbox_w) * blob.bbox_h);
  if (std::sqrt(l1 / l2) > p_.max_elongation || fill < p_.min_fill)
    return reject(&SegmentationStats::rejected_shape, Grown::Shape);
  blob.centre_px = Vec2(sx / n, sy / n);
  // Support of the grey-weighted centre: the blob dilated by the margin. Bright pixels beyond it (a hot
  // pixel, a speck next to the disc) must not pull the centre.
  const int m = p_.centroid_margin_px;
  sup_x_ = minx - m, sup_y_ = miny - m, sup_w_ = blob.bbox_w + 2 * m;
  const int sup_h = blob.bbox_h + 2 * m;
  sup_h_ = sup_h;
  support_.assign(static_cast<std::size_t>(sup_w_) * sup_h + 16, 0);  // + 16: Moments reads 16 at a time
  for (const Run& r : runs_)
    for (int dy = -m; dy <= m; ++dy)
      std::fill_n(support_.begin() + (r.y + dy - sup_y_) * sup_w_ + (r.a - m - sup_x_), r.b - r.a + 1 + 2 * m,
                  std::uint8_t{1});
  return Grown::Ok;
}

void Segmenter::measure(const cv::Mat& im, Blob& b, int level) const {
  // Background: a plane fitted to a ring just outside the blob, so that uneven light and vignetting
  // do not pull the centre. Centre: grey-weighted mean of (grey - plane) over a disc around the blob,
  // re-centred (at most twice) so that the window is symmetric about the answer.
  const int flip = p_.invert ? 255 : 0;
  const double rho = 0.5 * std::max(b.bbox_w, b.bbox_h) + p_.centroid_margin_px;
  const Vec2 c0 = b.centre_px;
  const int R = static_cast<int>(std::ceil(rho + 3));
  const int x0 = std::max(0, int(c0.x()) - R), x1 = std::min(im.cols - 1, int(c0.x()) + R + 1);
  const int y0 = std::max(0, int(c0.y()) - R), y1 = std::min(im.rows - 1, int(c0.y()) + R + 1);
  // Least-squares plane over the ring, from integer moments in coordinates about the nearest pixel
  // (ix, iy): each row's ring spans come from square roots taken for all rows first, the pixels from
  // Moments (16 at a time).
  const int ix = static_cast<int>(std::lround(c0.x())), iy = static_cast<int>(std::lround(c0.y()));
  Moments ring;
  const std::uint8_t one_level = static_cast<std::uint8_t>(std::clamp(level, 0, 255));  // as in grow()
  const double r_in2 = (rho + 0.5) * (rho + 0.5), r_out2 = (rho + 3) * (rho + 3);
  const int rows = y1 - y0 + 1;
  if (half_out_.size() < static_cast<std::size_t>(rows)) half_out_.resize(rows), half_in_.resize(rows);
  row_half_widths(r_out2, c0.y(), y0, rows, half_out_.data());
  row_half_widths(r_in2, c0.y(), y0, rows, half_in_.data());
  for (int y = y0; y <= y1; ++y) {
    const double dy = y - c0.y(), dy2 = dy * dy;
    if (dy2 > r_out2) continue;
    // Ring pixels of this row: r_in2 < (x - cx)^2 + dy^2 <= r_out2.
    const double wo = half_out_[y - y0];
    const int xa = std::max(x0, iceil(c0.x() - wo)), xb = std::min(x1, ifloor(c0.x() + wo));
    int ia = xb + 1, ib = xb;  // excluded inner span (empty when the row misses the inner disc)
    if (dy2 < r_in2) {
      const double wi = half_in_[y - y0];
      ia = iceil(c0.x() - wi), ib = ifloor(c0.x() + wi);
    }
    const std::uint8_t* row = im.ptr<std::uint8_t>(y);
    const std::uint8_t* trow =
        level < 0 ? block_thr_.data() + static_cast<std::size_t>((y >> block_shift_) * blocks_x_) : &one_level;
    // The ring's pixels of this row: [xa, xb] without the inner disc [ia, ib].
    ring.add_row(row, im.cols, xa, xb, ia, ib, ix, y - iy, flip, trow, level < 0 ? block_shift_ : 30, nullptr);
  }
  ring.reduce();
  const long n = ring.n, sx = ring.x, sy = ring.y, sxx = ring.xx, sxy = ring.xy, syy = ring.yy;
  const long sv = ring.v, svx = ring.vx, svy = ring.vy;
  Eigen::Vector3d plane(0, 0, 0);  // value at c0, slope along x, slope along y
  // Normal equations of the plane fit (symmetric 3x3), solved by cofactors: a ring is never degenerate
  // once it has 8 pixels around the blob, and this is cheaper than a factorisation per blob.
  const double m00 = double(n), m01 = double(sx), m02 = double(sy), m11 = double(sxx), m12 = double(sxy),
               m22 = double(syy);
  const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
  const double det = m00 * c00 + m01 * c01 + m02 * c02;
  if (n >= 8 && std::abs(det) > 1e-9 * std::abs(m00 * m11 * m22)) {
    const double c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
    const double r0 = double(sv), r1 = double(svx), r2 = double(svy);
    const double q0 = (c00 * r0 + c01 * r1 + c02 * r2) / det;  // about (ix, iy)
    const double q1 = (c01 * r0 + c11 * r1 + c12 * r2) / det;
    const double q2 = (c02 * r0 + c12 * r1 + c22 * r2) / det;
    plane << q0 + q1 * (c0.x() - ix) + q2 * (c0.y() - iy), q1, q2;
  } else {
    plane(0) = (level < 0 ? thr_at(int(c0.x()), int(c0.y())) : level) / 2.0;
  }

  const int sup_h = sup_h_;
  // Start the window at the grey-weighted centre of the blob's own pixels (above the plane): much
  // closer to the answer than the binary centre, so one pass usually settles. A function of the blob
  // alone, so the result does not depend on how the blob was found (full frame or tracking).
  Vec2 c = c0;
  {
    double w = 0, wx = 0, wy = 0;
    for (const Run& r : runs_) {
      const std::uint8_t* row = im.ptr<std::uint8_t>(r.y);
      const double py = plane(0) + plane(2) * (r.y - c0.y()) - plane(1) * c0.x();
      for (int x = r.a; x <= r.b; ++x) {
        const double v = (row[x] ^ flip) - (py + plane(1) * x);
        w += v, wx += v * x, wy += v * r.y;
      }
    }
    if (w > 0 && (Vec2(wx / w, wy / w) - c0).norm() < rho) c = Vec2(wx / w, wy / w);
  }
  double mass = 0;
  // Plane in the disc's coordinates about (ix, iy): P = A + B xi + C yi.
  const double pA = plane(0) + plane(1) * (ix - c0.x()) + plane(2) * (iy - c0.y()), pB = plane(1), pC = plane(2);
  for (int it = 0; it < 2; ++it) {
    // The disc around the current centre, intersected with the support's box (inside the image).
    const int cx0 = std::max({0, sup_x_, int(std::floor(c.x() - rho))});
    const int cx1 = std::min({im.cols - 1, sup_x_ + sup_w_ - 1, int(std::ceil(c.x() + rho))});
    const int cy0 = std::max({0, sup_y_, int(std::floor(c.y() - rho))});
    const int cy1 = std::min({im.rows - 1, sup_y_ + sup_h - 1, int(std::ceil(c.y() + rho))});
    if (cy1 >= cy0) {
      if (half_out_.size() < static_cast<std::size_t>(cy1 - cy0 + 1)) half_out_.resize(cy1 - cy0 + 1);
      row_half_widths(rho * rho, c.y(), cy0, cy1 - cy0 + 1, half_out_.data());
    }
    Moments d;
    for (int y = cy0; y <= cy1; ++y) {
      const double dy = y - c.y(), half2 = rho * rho - dy * dy;
      if (half2 < 0) continue;
      // This row's span of the disc, within the support.
      const double half = half_out_[y - cy0];
      const int xa = std::max(cx0, iceil(c.x() - half)), xb = std::min(cx1, ifloor(c.x() + half));
      const std::uint8_t* sup = support_.data() + static_cast<std::size_t>(y - sup_y_) * sup_w_ - sup_x_;
      d.add_row(im.ptr<std::uint8_t>(y), im.cols, xa, xb, xb + 1, xb, ix, y - iy, flip, nullptr, 0, sup);
    }
    d.reduce();
    // Sums of w = v - P over the disc, and of w xi, w yi; then back to image coordinates.
    const double sw = d.v - (pA * d.n + pB * d.x + pC * d.y);
    const double swxi = d.vx - (pA * d.x + pB * d.xx + pC * d.xy);
    const double swyi = d.vy - (pA * d.y + pB * d.xy + pC * d.yy);
    const double swx = swxi + ix * sw, swy = swyi + iy * sw;
    if (sw <= 0) break;
    const Vec2 next(swx / sw, swy / sw);
    mass = sw;
    if ((next - c).norm() > rho) break;  // should not happen; keep the binary centre
    const bool settled = (next - c).norm() < 0.05;  // a window this close to symmetric changes nothing
    c = next;
    if (settled) break;
  }
  b.centre_px = c;
  b.mass = mass;
  if (p_.centre == CentreMethod::DiscFit && mass > 0) {
    // From the mean, refit the disc: its rim carries the position, its flat inside only noise. One
    // Gauss-Newton step: from a start as good as the mean it is as efficient as the converged fit
    // (measured: within 8% of the Cramer-Rao bound either way) at half the cost.
    const PlaneBackground bg{c0, plane(0), plane(1), plane(2)};
    const DiscFit fit = fit_disc(im, p_.invert, bg, disc_fit_start(im, p_.invert, bg, c, mass), 1);
    if (fit.ok) b.centre_px = fit.centre_px;
  }
}

}  // namespace humanpt
