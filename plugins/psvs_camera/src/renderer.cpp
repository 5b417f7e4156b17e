#include <humanpt/psvs/renderer.hpp>

#include "config_items.hpp"
#include "disc_raster.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>

namespace humanpt {
namespace {

using raster::LensGrid;
using raster::PixelBox;
using raster::ViewCamera;
using raster::disc_view;
using raster::distorted_bounds;
using raster::face_visible;
using raster::pixels_touching;
using raster::rasterise_disc;
using raster::views_of;

// ---------------------------------------------------------------------------------------------
// Counter-based randomness: every random value is a pure function of (seed, purpose, index), so an
// image does not depend on the order or the region in which it is rendered.

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Separate streams, so that e.g. adding specks does not change the noise.
enum class Stream : std::uint64_t { Noise = 1, Specks = 2, HotPixels = 3 };

std::uint64_t stream_key(std::uint64_t seed, Stream stream, std::uint64_t frame_seed) {
  return splitmix64(splitmix64(splitmix64(seed) + static_cast<std::uint64_t>(stream)) + frame_seed);
}

double uniform01(std::uint64_t key, std::uint64_t counter) {
  return static_cast<double>(splitmix64(key + counter) >> 11) * 0x1.0p-53;
}

// Standard normal quantiles at the midpoints of 2^16 equal-probability bins, rescaled to unit variance:
// 16 random bits give one Gaussian sample by a table look-up (tails reach 4.3 sigma), so a 64-bit hash
// gives four samples. This is what makes full-frame noise cost about a millisecond.
const std::vector<float>& gaussian_table() {
  static const std::vector<float> table = [] {
    constexpr int n = 1 << 16;
    std::vector<double> q(n);
    double x = 0;
    for (int i = n / 2; i < n; ++i) {
      // Newton on the upper tail probability (no cancellation near 1), from the previous quantile.
      const double tail = (n - i - 0.5) / n;
      for (int it = 0; it < 50; ++it) {
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * kPi);
        const double step = (0.5 * std::erfc(x / std::sqrt(2.0)) - tail) / pdf;
        x += step;
        if (std::abs(step) < 1e-13) break;
      }
      q[i] = x;
      q[n - 1 - i] = -x;
    }
    double var = 0;
    for (double v : q) var += v * v;
    const double scale = 1.0 / std::sqrt(var / n);
    std::vector<float> t(n);
    for (int i = 0; i < n; ++i) t[i] = static_cast<float>(q[i] * scale);
    return t;
  }();
  return table;
}

// Adds sigma * N(0, 1) to the pixels [x0, x1) of row y. Pixel k = y * width + x takes lane k % 4 of
// hash(k / 4), a function of the pixel alone.
void add_noise_span(float* row, int y, int x0, int x1, int width, std::uint64_t key, float sigma,
                    const float* table) {
  auto sample = [&](std::uint64_t k) {
    return table[(splitmix64(key + (k >> 2)) >> (16 * (k & 3))) & 0xFFFF];
  };
  std::uint64_t k = static_cast<std::uint64_t>(y) * width + x0;
  const std::uint64_t end = static_cast<std::uint64_t>(y) * width + x1;
  float* p = row + x0;
  for (; k < end && (k & 3) != 0; ++k) *p++ += sigma * sample(k);
  for (; k + 4 <= end; k += 4, p += 4) {
    const std::uint64_t h = splitmix64(key + (k >> 2));
    p[0] += sigma * table[h & 0xFFFF];
    p[1] += sigma * table[(h >> 16) & 0xFFFF];
    p[2] += sigma * table[(h >> 32) & 0xFFFF];
    p[3] += sigma * table[h >> 48];
  }
  for (; k < end; ++k) *p++ += sigma * sample(k);
}

// ---------------------------------------------------------------------------------------------
// Image-plane helpers.

/// Vignetting factor 1 - k (r / r_corner)^2, r from the image centre ((w-1)/2, (h-1)/2).
struct Vignetting {
  double cx, cy, k_over_corner_sq;
  Vignetting(int width, int height, double k)
      : cx(0.5 * (width - 1)), cy(0.5 * (height - 1)), k_over_corner_sq(k / (cx * cx + cy * cy)) {}
  double factor(int i, int j) const {
    return 1.0 - k_over_corner_sq * ((i - cx) * (i - cx) + (j - cy) * (j - cy));
  }
};

bool inside_image(const Vec2& p, int width, int height) {
  return p.x() >= -0.5 && p.x() <= width - 0.5 && p.y() >= -0.5 && p.y() <= height - 0.5;
}

// ---------------------------------------------------------------------------------------------
// Nuisances drawn on top: shapes given by a signed distance in px (negative inside, 1-Lipschitz), so
// that only pixels within half a diagonal of the edge are supersampled and empty runs are skipped.

template <class SignedDistance>
void paint_shape(cv::Mat& work, const PixelBox& bounds, const SignedDistance& sdf, float grey, int samples) {
  constexpr double kHalfDiagonal = 0.7072;
  const PixelBox box = bounds.clipped(work.cols, work.rows);
  const double step = 1.0 / samples;
  for (int j = box.y0; j <= box.y1; ++j) {
    float* row = work.ptr<float>(j);
    for (int i = box.x0; i <= box.x1; ++i) {
      const double d = sdf(i, j);
      if (d >= kHalfDiagonal) {
        // 1-Lipschitz: the next floor(d - half diagonal) pixels of the row are outside too.
        i += static_cast<int>(d - kHalfDiagonal);
        continue;
      }
      double cover = 1.0;
      if (d > -kHalfDiagonal) {
        // Same linear ramp per sample cell as for the discs, here with the exact distance.
        double covered = 0;
        for (int a = 0; a < samples; ++a)
          for (int b = 0; b < samples; ++b)
            covered += std::clamp(0.5 - samples * sdf(i - 0.5 + (b + 0.5) * step, j - 0.5 + (a + 0.5) * step),
                                  0.0, 1.0);
        cover = covered / (samples * samples);
      }
      // A bright nuisance never darkens what is below it.
      row[i] += static_cast<float>(cover * std::max(0.0, static_cast<double>(grey - row[i])));
    }
  }
}

struct Speck {
  Vec2 centre_px;
  double radius_px;
};

// Specks (dust) and hot pixels are defects of the optics and the sensor: their positions depend on the
// seed only, not on the frame, and they are kept apart so that each one stays countable.
std::vector<Speck> speck_positions(const RenderOptions& o, int width, int height) {
  std::vector<Speck> specks;
  const std::uint64_t key = stream_key(o.seed, Stream::Specks, 0);
  for (std::uint64_t attempt = 0;
       attempt < 50u * o.speck_count && static_cast<int>(specks.size()) < o.speck_count; ++attempt) {
    const double r = 0.5 + uniform01(key, 3 * attempt);
    const Vec2 c(2 + uniform01(key, 3 * attempt + 1) * (width - 5),
                 2 + uniform01(key, 3 * attempt + 2) * (height - 5));
    const bool apart = std::none_of(specks.begin(), specks.end(), [&](const Speck& s) {
      return (s.centre_px - c).norm() < s.radius_px + r + 3;
    });
    if (apart) specks.push_back({c, r});
  }
  return specks;
}

std::vector<int> hot_pixel_indices(const RenderOptions& o, int width, int height) {
  std::vector<int> pixels;
  std::unordered_set<int> used;
  const std::uint64_t key = stream_key(o.seed, Stream::HotPixels, 0);
  const double total = static_cast<double>(width) * height;
  const int count = std::min(o.hot_pixel_count, width * height);
  for (std::uint64_t counter = 0; static_cast<int>(pixels.size()) < count; ++counter) {
    const int k = std::min(static_cast<int>(uniform01(key, counter) * total), width * height - 1);
    if (used.insert(k).second) pixels.push_back(k);
  }
  return pixels;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double t = len_sq > 0 ? std::clamp((p - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// ---------------------------------------------------------------------------------------------
// The steps of one frame.

constexpr int kFine = 2;  // sub-pixel grid of a blurred disc

/// Adds the image of one disc in one view (coverage, blur, vignetting) into `work`. Returns the box it
/// touched, or nullopt when the view does not see the disc's face or the disc is outside the image.
std::optional<PixelBox> add_disc(const Disc& disc, const ViewCamera& cam, const RenderOptions& opt,
                                 const Vignetting& vignetting, const PsvsModel& model, cv::Mat& work) {
  const auto dv = disc_view(disc, cam);
  if (!dv) return std::nullopt;
  const bool lens = model.has_distortion();
  const int blur_radius_px = opt.blur_sigma_px > 0 ? static_cast<int>(std::ceil(3.5 * opt.blur_sigma_px)) : 0;
  const auto bounds = lens ? distorted_bounds(model, dv->u_min, dv->u_max, dv->v_min, dv->v_max)
                           : std::array<double, 4>{dv->u_min, dv->u_max, dv->v_min, dv->v_max};
  const PixelBox ellipse = pixels_touching(bounds[0], bounds[1], bounds[2], bounds[3]);
  const PixelBox box = ellipse.grown(blur_radius_px).clipped(work.cols, work.rows);
  const PixelBox raster = ellipse.clipped(work.cols, work.rows);
  if (box.empty() || raster.empty()) return std::nullopt;

  const float grey = static_cast<float>(opt.source_grey * disc.brightness);
  cv::Mat patch = cv::Mat::zeros(box.height(), box.width(), CV_32F);
  if (blur_radius_px == 0) {
    const LensGrid grid{&model, 1.0, 0.0, 0.0};
    rasterise_disc(*dv, raster, {box.x0, box.y0}, opt.supersampling, grey, patch, lens ? &grid : nullptr);
  } else {
    // A lens blurs before the pixels integrate. Blurring the pixel image instead keeps the sampling
    // bias of a sharp disc (its pixel centroid is off the ellipse centre by up to 0.005 px), so the disc
    // is drawn on a kFine x finer grid, blurred there, and each pixel is the mean of its kFine^2 cells.
    ViewCamera fine = cam;
    fine.au *= kFine, fine.av *= kFine;
    fine.u0 = kFine * (cam.u0 - box.x0 + 0.5) - 0.5;
    fine.v0 = kFine * (cam.v0 - box.y0 + 0.5) - 0.5;
    const auto fdv = disc_view(disc, fine);  // the same disc: visible whenever dv is
    if (!fdv) return std::nullopt;
    cv::Mat fine_patch = cv::Mat::zeros(box.height() * kFine, box.width() * kFine, CV_32F);
    const int fine_samples = std::max(2, opt.supersampling / kFine);
    if (!lens) {
      const PixelBox fraster =
          pixels_touching(fdv->u_min, fdv->u_max, fdv->v_min, fdv->v_max).clipped(fine_patch.cols, fine_patch.rows);
      if (!fraster.empty()) rasterise_disc(*fdv, fraster, {0, 0}, fine_samples, grey, fine_patch);
    } else {
      // The fine grid's cells go through the lens to the ideal image, where the image-frame view dv
      // maps them onto the disc.
      auto to_fine = [&](double u, double x0) { return kFine * (u - x0 + 0.5) - 0.5; };
      const PixelBox fraster = pixels_touching(to_fine(bounds[0], box.x0), to_fine(bounds[1], box.x0),
                                               to_fine(bounds[2], box.y0), to_fine(bounds[3], box.y0))
                                   .clipped(fine_patch.cols, fine_patch.rows);
      const LensGrid grid{&model, double(kFine), double(box.x0), double(box.y0)};
      if (!fraster.empty()) rasterise_disc(*dv, fraster, {0, 0}, fine_samples, grey, fine_patch, &grid);
    }
    const double sigma_fine = kFine * opt.blur_sigma_px;
    const int k = 2 * static_cast<int>(std::ceil(3.5 * sigma_fine)) + 1;
    // Zero outside the patch: its margin holds the whole kernel, so the blur keeps the mass.
    cv::GaussianBlur(fine_patch, fine_patch, cv::Size(k, k), sigma_fine, sigma_fine, cv::BORDER_CONSTANT);
    cv::resize(fine_patch, patch, patch.size(), 0, 0, cv::INTER_AREA);  // the mean of each pixel's cells
  }
  for (int r = 0; r < box.height(); ++r) {
    const int j = box.y0 + r;
    const float* in = patch.ptr<float>(r);
    float* out = work.ptr<float>(j);
    for (int c = 0; c < box.width(); ++c)
      out[box.x0 + c] += in[c] * static_cast<float>(vignetting.factor(box.x0 + c, j));
  }
  return box;
}

constexpr int kNoiseMarginPx = 24;

/// Gaussian noise over the whole image, or only inside `boxes` (merged row by row, so that no pixel
/// gets noise twice where boxes overlap).
void add_noise(cv::Mat& work, const RenderOptions& opt, std::uint64_t frame_seed,
               const std::vector<PixelBox>& boxes) {
  if (!(opt.noise_sigma > 0)) return;
  const std::uint64_t key = stream_key(opt.seed, Stream::Noise, frame_seed);
  const float sigma = static_cast<float>(opt.noise_sigma);
  const float* table = gaussian_table().data();
  const int w = work.cols;
  if (opt.noise_everywhere) {
    for (int j = 0; j < work.rows; ++j) add_noise_span(work.ptr<float>(j), j, 0, w, w, key, sigma, table);
    return;
  }
  std::vector<std::pair<int, int>> spans;
  int rows_from = work.rows, rows_to = -1;  // only the rows some box covers
  for (const PixelBox& b : boxes) rows_from = std::min(rows_from, b.y0), rows_to = std::max(rows_to, b.y1);
  for (int j = std::max(rows_from, 0); j <= std::min(rows_to, work.rows - 1); ++j) {
    spans.clear();
    for (const PixelBox& b : boxes)
      if (j >= b.y0 && j <= b.y1) spans.emplace_back(b.x0, b.x1 + 1);
    std::sort(spans.begin(), spans.end());
    int covered_to = 0;
    for (const auto& [from, to] : spans) {
      const int start = std::max(from, covered_to);
      if (start < to) add_noise_span(work.ptr<float>(j), j, start, to, w, key, sigma, table);
      covered_to = std::max(covered_to, to);
    }
  }
}

void paint_streak(cv::Mat& work, const Streak& s, int samples) {
  const double half = 0.5 * s.width_px;
  const PixelBox bounds = pixels_touching(
      std::min(s.from_px.x(), s.to_px.x()) - half, std::max(s.from_px.x(), s.to_px.x()) + half,
      std::min(s.from_px.y(), s.to_px.y()) - half, std::max(s.from_px.y(), s.to_px.y()) + half);
  paint_shape(
      work, bounds, [&](double u, double v) { return distance_to_segment(Vec2(u, v), s.from_px, s.to_px) - half; },
      static_cast<float>(s.grey), samples);
}

int shape_samples(const RenderOptions& opt) { return std::clamp(opt.supersampling, 4, 16); }

/// Specks, hot pixels and the streaks in front, drawn over everything else.
void paint_defects(cv::Mat& work, const RenderOptions& opt) {
  const int w = work.cols, h = work.rows;
  const int samples = shape_samples(opt);
  for (const Speck& s : speck_positions(opt, w, h)) {
    const double r = s.radius_px;
    const PixelBox bounds =
        pixels_touching(s.centre_px.x() - r, s.centre_px.x() + r, s.centre_px.y() - r, s.centre_px.y() + r);
    paint_shape(
        work, bounds, [&](double u, double v) { return (Vec2(u, v) - s.centre_px).norm() - r; },
        static_cast<float>(opt.speck_grey), samples);
  }
  for (int k : hot_pixel_indices(opt, w, h)) work.at<float>(k / w, k % w) = 255.0f;
  for (const Streak& s : opt.streaks)
    if (!s.behind_sources) paint_streak(work, s, samples);
}

// ---------------------------------------------------------------------------------------------
// Options: one place for the valid ranges, used by from_config (error at the key) and the constructor.

struct OptionProblem {
  std::string key;
  int streak = -1;  // index into streaks when the key belongs to one
  std::string what;
};

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::optional<OptionProblem> find_problem(const RenderOptions& o) {
  auto range = [](const char* key, double v, double lo, double hi, bool hi_open,
                  int streak = -1) -> std::optional<OptionProblem> {
    if (v >= lo && (hi_open ? v < hi : v <= hi)) return std::nullopt;
    return OptionProblem{key, streak,
                         "expected a value in [" + number_text(lo) + ", " + number_text(hi) +
                             (hi_open ? ")" : "]") + ", got " + number_text(v)};
  };
  std::optional<OptionProblem> p;
  if ((p = range("background_grey", o.background_grey, 0, 255, false))) return p;
  if ((p = range("source_grey", o.source_grey, 0, 1000, false))) return p;
  if ((p = range("vignetting", o.vignetting, 0, 1, true))) return p;
  if ((p = range("blur_sigma_px", o.blur_sigma_px, 0, 20, false))) return p;
  if ((p = range("noise_sigma", o.noise_sigma, 0, 100, false))) return p;
  if ((p = range("speck_count", o.speck_count, 0, 1000, false))) return p;
  if ((p = range("speck_grey", o.speck_grey, 0, 255, false))) return p;
  if ((p = range("hot_pixel_count", o.hot_pixel_count, 0, 100000, false))) return p;
  if ((p = range("supersampling", o.supersampling, 1, 64, false))) return p;
  for (int i = 0; i < static_cast<int>(o.streaks.size()); ++i) {
    const Streak& s = o.streaks[i];
    if (!(s.width_px > 0 && s.width_px <= 2000))
      return OptionProblem{"width_px", i, "expected a value in (0, 2000], got " + number_text(s.width_px)};
    if ((p = range("grey", s.grey, 0, 255, false, i))) return p;
  }
  return std::nullopt;
}

std::uint64_t read_seed(const ConfigNode& section, std::uint64_t fallback) {
  const ConfigNode n = section.child("seed");
  if (!n.defined()) return fallback;
  std::uint64_t v = 0;
  const std::string text = n.yaml().IsScalar() ? n.yaml().Scalar() : std::string();
  if (text.empty() || text[0] == '-' || !YAML::convert<std::uint64_t>::decode(n.yaml(), v))
    n.fail("expected a non-negative integer, got " + (text.empty() ? std::string("a list or map") : text));
  return v;
}

}  // namespace

RenderOptions RenderOptions::from_config(const ConfigNode& s) {
  RenderOptions o;
  if (!s.defined()) return o;
  s.check_keys({"background_grey", "background_gradient", "source_grey", "vignetting", "blur_sigma_px",
                "noise_sigma", "noise_everywhere", "speck_count", "speck_grey", "hot_pixel_count", "streaks",
                "supersampling", "seed"});
  o.background_grey = s.get<double>("background_grey", o.background_grey);
  o.background_gradient = s.get<Vec2>("background_gradient", o.background_gradient);
  o.source_grey = s.get<double>("source_grey", o.source_grey);
  o.vignetting = s.get<double>("vignetting", o.vignetting);
  o.blur_sigma_px = s.get<double>("blur_sigma_px", o.blur_sigma_px);
  o.noise_sigma = s.get<double>("noise_sigma", o.noise_sigma);
  o.noise_everywhere = s.get<bool>("noise_everywhere", o.noise_everywhere);
  o.speck_count = s.get<int>("speck_count", o.speck_count);
  o.speck_grey = s.get<double>("speck_grey", o.speck_grey);
  o.hot_pixel_count = s.get<int>("hot_pixel_count", o.hot_pixel_count);
  o.supersampling = s.get<int>("supersampling", o.supersampling);
  o.seed = read_seed(s, o.seed);

  const ConfigNode list = s.child("streaks");
  if (list.defined()) {
    if (!list.yaml().IsSequence())
      list.fail("expected a list of {from: [u, v], to: [u, v], width_px, grey, behind}");
    for (int i = 0; i < static_cast<int>(list.yaml().size()); ++i) {
      const ConfigNode e = detail::list_item(list, i);
      e.check_keys({"from", "to", "width_px", "grey", "behind"});
      Streak st;
      st.from_px = e.require<Vec2>("from");
      st.to_px = e.require<Vec2>("to");
      st.width_px = e.get<double>("width_px", st.width_px);
      st.grey = e.get<double>("grey", st.grey);
      st.behind_sources = e.get<bool>("behind", st.behind_sources);
      o.streaks.push_back(st);
    }
  }

  if (const auto p = find_problem(o)) {
    const ConfigNode owner = p->streak >= 0 ? detail::list_item(list, p->streak) : s;
    owner.child(p->key).fail(p->what);
  }
  return o;
}

PsvsRenderer::PsvsRenderer(const PsvsModel& model, const RenderOptions& options)
    : model_(model), opt_(options) {
  if (const auto p = find_problem(opt_)) {
    const std::string where = p->streak >= 0 ? "streaks[" + std::to_string(p->streak) + "]." : "";
    throw std::invalid_argument("RenderOptions::" + where + p->key + ": " + p->what);
  }
  // Background and vignetting are the same for every frame: computed once.
  const int w = model_.params().image_width, h = model_.params().image_height;
  const Vignetting vignetting(w, h, opt_.vignetting);
  background_.create(h, w, CV_32F);
  for (int j = 0; j < h; ++j) {
    float* row = background_.ptr<float>(j);
    for (int i = 0; i < w; ++i) {
      const double level = opt_.background_grey + opt_.background_gradient.x() * (i - vignetting.cx) +
                           opt_.background_gradient.y() * (j - vignetting.cy);
      row[i] = static_cast<float>(level * vignetting.factor(i, j));
    }
  }
  background_.convertTo(background8_, CV_8U);
  gaussian_table();  // build the table now, not inside the first frame
}

std::vector<DiscTruth> PsvsRenderer::render(const std::vector<Disc>& discs, cv::Mat& image,
                                            std::uint64_t frame_seed) const {
  const int w = model_.params().image_width, h = model_.params().image_height;
  const Vignetting vignetting(w, h, opt_.vignetting);
  const auto views = views_of(model_);
  // Fast path (noise only around the discs, no defects): everything outside the disc boxes is the
  // fixed background, so only the boxes are drawn in float; the rest is a copy of the 8-bit background.
  const bool local = !opt_.noise_everywhere && opt_.speck_count == 0 && opt_.hot_pixel_count == 0 &&
                     opt_.streaks.empty();
  cv::Mat full;
  cv::Mat& work = local ? work_ : full;
  if (local) {
    if (work_.empty()) work_ = background_.clone();
    for (const cv::Rect& r : dirty_) background_(r).copyTo(work_(r));  // undo the last frame's discs
  } else {
    full = background_.clone();
    // Lit regions behind the TOB: part of the background, so the discs add on them and the noise covers them.
    for (const Streak& st : opt_.streaks)
      if (st.behind_sources) paint_streak(full, st, shape_samples(opt_));
  }

  std::vector<DiscTruth> truths;
  std::vector<PixelBox> render_boxes;
  for (const Disc& disc : discs) {
    DiscTruth truth;
    const auto projected = model_.project(disc.centre_mm);
    if (projected) truth.centre_px = *projected;
    // In the image as measured: through the lens when the model has distortion.
    truth.visible_right = projected && face_visible(disc, views[0].centre_mm) &&
                          inside_image(model_.distort(projected->right), w, h);
    truth.visible_left = projected && face_visible(disc, views[1].centre_mm) &&
                         inside_image(model_.distort(projected->left), w, h);
    truths.push_back(truth);
    for (const ViewCamera& cam : views)
      // The fast mode's noise must cover everything a detector reads around a blob (its tracking
      // window, background ring and centre), not just the disc's own pixels.
      if (const auto box = add_disc(disc, cam, opt_, vignetting, model_, work))
        render_boxes.push_back(box->grown(kNoiseMarginPx).clipped(work.cols, work.rows));
  }
  add_noise(work, opt_, frame_seed, render_boxes);
  if (!local) {
    paint_defects(work, opt_);
    work.convertTo(image, CV_8U);  // rounds to nearest and saturates to [0, 255]
    return truths;
  }
  // Outside the new boxes the output is the 8-bit background. Into last frame's buffer (same
  // allocation, size, type and stride; the reference in last_output_ keeps anybody else from getting
  // that address) only last frame's boxes need restoring; any other buffer gets the whole frame.
  const bool same_buffer = image.u != nullptr && image.u == last_output_.u && image.data == last_output_.data &&
                           image.rows == h && image.cols == w && image.type() == CV_8UC1 &&
                           image.step[0] == last_output_.step[0];
  if (same_buffer) {
    for (const cv::Rect& r : dirty_) {
      cv::Mat roi = image(r);
      background8_(r).copyTo(roi);
    }
  } else {
    background8_.copyTo(image);
    last_output_ = image.u != nullptr ? image : cv::Mat();
  }
  dirty_.clear();
  for (const PixelBox& b : render_boxes) {
    const cv::Rect r(b.x0, b.y0, b.width(), b.height());
    cv::Mat roi = image(r);
    work_(r).convertTo(roi, CV_8U);
    dirty_.push_back(r);
  }
  return truths;
}

cv::Mat PsvsRenderer::render_expected(const std::vector<Disc>& discs) const {
  const int w = model_.params().image_width, h = model_.params().image_height;
  const Vignetting vignetting(w, h, opt_.vignetting);
  cv::Mat work = background_.clone();
  for (const Streak& st : opt_.streaks)
    if (st.behind_sources) paint_streak(work, st, shape_samples(opt_));
  for (const Disc& disc : discs)
    for (const ViewCamera& cam : views_of(model_)) add_disc(disc, cam, opt_, vignetting, model_, work);
  return work;
}

std::vector<Disc> tob_discs(const TobLayout& layout, const Pose& cTg) {
  const auto sources_g = layout.sources_in_g();
  const Vec3 normal = -cTg.linear().col(2);  // the light face looks along -w
  std::vector<Disc> discs;
  for (const Vec3& s : sources_g) {
    Disc d;
    d.centre_mm = cTg * s;
    d.normal = normal;
    d.diameter_mm = layout.source_diameter_mm;
    discs.push_back(d);
  }
  return discs;
}

}  // namespace humanpt
