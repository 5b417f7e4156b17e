#include <humanpt/report/plot.hpp>
#include <humanpt/report/png_file.hpp>


#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace humanpt::report {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kShift = 4;  // fractional bits of drawing coordinates: sub-pixel anti-aliased lines
const cv::Scalar kText(25, 25, 25), kFrame(70, 70, 70), kGrid(230, 230, 230), kWhite(255, 255, 255);

struct Range {
  double lo = 0, hi = 1;
  double span() const { return hi - lo; }
};

// Sizes of text, margins and lines for one image, scaled from a 900 x 650 reference.
struct Style {
  double s = 1;
  double title() const { return 0.62 * s; }
  double label() const { return 0.52 * s; }
  double tick() const { return 0.44 * s; }
  int px(double v) const { return static_cast<int>(std::lround(v * s)); }
};

cv::Scalar bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }
bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

cv::Size text_size(const std::string& text, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

void put_text(cv::Mat& img, const std::string& text, cv::Point bottom_left, double scale, int thickness = 1) {
  cv::putText(img, text, bottom_left, kFont, scale, kText, thickness, cv::LINE_AA);
}

// Thickness of a vertical label: its text height plus the descender.
int vertical_text_width(double scale) {
  int baseline = 0;
  return cv::getTextSize("Ag", kFont, scale, 1, &baseline).height + baseline + 2;
}

// OpenCV cannot rotate text: draw it on a strip, rotate the strip and paste it centred at `centre`.
void put_vertical_text(cv::Mat& img, const std::string& text, cv::Point centre, double scale) {
  const cv::Size ts = text_size(text, scale);
  cv::Mat strip(vertical_text_width(scale), ts.width + 4, CV_8UC3, kWhite);
  cv::putText(strip, text, {2, text_size("Ag", scale).height + 1}, kFont, scale, kText, 1, cv::LINE_AA);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect dst(centre.x - strip.cols / 2, centre.y - strip.rows / 2, strip.cols, strip.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() > 0) strip(clipped - dst.tl()).copyTo(img(clipped));
}

std::string tick_text(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// Data range padded by 5% each side; a flat range is opened around its value.
Range padded(double lo, double hi) {
  const double mag = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= 1e-9 * std::max(1.0, mag)) {
    const double d = mag > 0 ? 0.01 * mag : 1.0;
    return {lo - d, hi + d};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

struct Layout {
  Range xr, yr;
  AxisTicks xt, yt;
  cv::Rect plot;
  bool has_data = false;
};

// Margins depend on the y tick labels, which depend on the plot height (and, at equal aspect, on the
// ranges): two passes settle it.
Layout layout_plot(const LinePlot& p, cv::Rect area, Range xr, Range yr, const Style& st, int min_left) {
  const int pad = st.px(12);
  const int tick_h = text_size("0", st.tick()).height;
  const int top = pad + (p.title().empty() ? 0 : text_size("Ag", st.title(), 2).height + pad);
  const int x_label_h = p.x_label().empty() ? 0 : text_size("Ag", st.label()).height + pad;
  const int bottom = pad / 2 + st.px(6) + tick_h + pad + x_label_h;
  const int label_w = p.y_label().empty() ? 0 : vertical_text_width(st.label()) + pad;
  Layout L;
  int tick_w = st.px(40);
  for (int pass = 0; pass < 2; ++pass) {
    const int left = std::max(min_left, pad + label_w + tick_w + st.px(10));
    L.plot = cv::Rect(area.x + left, area.y + top, std::max(20, area.width - left - st.px(22)),
                      std::max(20, area.height - top - bottom));
    L.xr = xr;
    L.yr = yr;
    if (p.equal_aspect()) {  // grow the tighter axis so that one pixel is the same length on both
      const double u = std::max(xr.span() / L.plot.width, yr.span() / L.plot.height);
      const double cx = 0.5 * (xr.lo + xr.hi), cy = 0.5 * (yr.lo + yr.hi);
      L.xr = {cx - 0.5 * u * L.plot.width, cx + 0.5 * u * L.plot.width};
      L.yr = {cy - 0.5 * u * L.plot.height, cy + 0.5 * u * L.plot.height};
    }
    L.yt = nice_ticks(L.yr.lo, L.yr.hi, std::clamp(L.plot.height / st.px(55), 3, 9));
    tick_w = 0;
    for (double v : L.yt.values) tick_w = std::max(tick_w, text_size(tick_text(v, L.yt.decimals), st.tick()).width);
  }
  // Fewer x ticks until their labels no longer touch.
  for (int target = std::clamp(L.plot.width / st.px(90), 3, 10);; --target) {
    L.xt = nice_ticks(L.xr.lo, L.xr.hi, target);
    int widest = 0;
    for (double v : L.xt.values) widest = std::max(widest, text_size(tick_text(v, L.xt.decimals), st.tick()).width);
    const double gap_px = L.xt.step / L.xr.span() * L.plot.width;
    if (gap_px > widest + st.px(14) || target <= 2) break;
  }
  return L;
}

void draw_axes(cv::Mat& img, const LinePlot& p, cv::Rect area, const Layout& L, const Style& st) {
  const cv::Rect& r = L.plot;
  auto px_x = [&](double x) { return r.x + static_cast<int>(std::lround((x - L.xr.lo) / L.xr.span() * r.width)); };
  auto px_y = [&](double y) {
    return r.y + r.height - static_cast<int>(std::lround((y - L.yr.lo) / L.yr.span() * r.height));
  };
  const int tick_len = st.px(5);
  for (double v : L.xt.values) {
    const int x = px_x(v);
    cv::line(img, {x, r.y}, {x, r.y + r.height}, kGrid, 1);
    cv::line(img, {x, r.y + r.height}, {x, r.y + r.height + tick_len}, kFrame, 1);
    const std::string t = tick_text(v, L.xt.decimals);
    const cv::Size ts = text_size(t, st.tick());
    put_text(img, t, {x - ts.width / 2, r.y + r.height + tick_len + st.px(5) + ts.height}, st.tick());
  }
  for (double v : L.yt.values) {
    const int y = px_y(v);
    cv::line(img, {r.x, y}, {r.x + r.width, y}, kGrid, 1);
    cv::line(img, {r.x - tick_len, y}, {r.x, y}, kFrame, 1);
    const std::string t = tick_text(v, L.yt.decimals);
    const cv::Size ts = text_size(t, st.tick());
    put_text(img, t, {r.x - tick_len - st.px(5) - ts.width, y + ts.height / 2}, st.tick());
  }
  cv::rectangle(img, r, kFrame, 1);
  if (!p.title().empty()) {
    const cv::Size ts = text_size(p.title(), st.title(), 2);
    put_text(img, p.title(), {r.x + (r.width - ts.width) / 2, area.y + st.px(12) + ts.height}, st.title(), 2);
  }
  if (!p.x_label().empty()) {
    const cv::Size ts = text_size(p.x_label(), st.label());
    put_text(img, p.x_label(), {r.x + (r.width - ts.width) / 2, area.y + area.height - st.px(12)}, st.label());
  }
  if (!p.y_label().empty()) {
    const int w = vertical_text_width(st.label());
    put_vertical_text(img, p.y_label(), {area.x + st.px(12) + w / 2, r.y + r.height / 2}, st.label());
  }
}

// Pixel coordinates (with kShift fractional bits) of each series' finite points, split at gaps.
using Runs = std::vector<std::vector<cv::Point>>;
Runs series_runs(const Series& s, const Layout& L) {
  Runs runs(1);
  const cv::Rect& r = L.plot;
  const double k = 1 << kShift;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!finite(s.x[i], s.y[i])) {
      if (!runs.back().empty()) runs.emplace_back();
      continue;
    }
    const double px = r.x + (s.x[i] - L.xr.lo) / L.xr.span() * r.width;
    const double py = r.y + r.height - (s.y[i] - L.yr.lo) / L.yr.span() * r.height;
    runs.back().emplace_back(static_cast<int>(std::lround(px * k)), static_cast<int>(std::lround(py * k)));
  }
  if (runs.back().empty()) runs.pop_back();
  return runs;
}

// Large markers (a single point of interest) get a dark outline so that they stand out of a cloud.
void draw_marker(cv::Mat& img, cv::Point p, Rgb c, int radius_px) {
  cv::circle(img, p, radius_px << kShift, bgr(c), cv::FILLED, cv::LINE_AA, kShift);
  if (radius_px >= 5) cv::circle(img, p, radius_px << kShift, kText, 1, cv::LINE_AA, kShift);
}

int line_width(const Series& s, std::size_t n, const Layout& L, const Style& st) {
  if (s.width_px > 0) return s.width_px;
  return n * 3 > static_cast<std::size_t>(L.plot.width) ? 1 : std::max(1, st.px(2));
}

int marker_radius(const Series& s, std::size_t n, const Style& st) {
  if (s.marker_px > 0) return s.marker_px;
  return std::max(2, n > 400 ? st.px(2) : st.px(3));
}

void draw_series(cv::Mat& img, const Series& s, const Runs& runs, const Layout& L, const Style& st) {
  std::size_t n = 0;
  for (const auto& run : runs) n += run.size();
  const int width = line_width(s, n, L, st), radius = marker_radius(s, n, st);
  for (const auto& run : runs) {
    const cv::Rect box = cv::boundingRect(run);
    const bool point_like = box.width < (2 << kShift) && box.height < (2 << kShift);
    if (s.style != SeriesStyle::kMarkers && !point_like)
      cv::polylines(img, std::vector<std::vector<cv::Point>>{run}, false, bgr(s.colour), width, cv::LINE_AA, kShift);
    if (s.style != SeriesStyle::kLine || point_like)
      for (const cv::Point& p : run) draw_marker(img, p, s.colour, radius);
  }
}

// Legend in the plot corner that hides the fewest data points.
void draw_legend(cv::Mat& img, const LinePlot& p, const Layout& L, const std::vector<Runs>& runs, const Style& st) {
  std::vector<const Series*> items;
  for (const auto& s : p.series())
    if (!s.label.empty()) items.push_back(&s);
  if (items.empty() || !p.legend()) return;
  const int row_h = text_size("Ag", st.tick()).height + st.px(10);
  const int sample_w = st.px(26);
  int text_w = 0;
  for (const auto* s : items) text_w = std::max(text_w, text_size(s->label, st.tick()).width);
  const cv::Size box(sample_w + text_w + st.px(24), row_h * static_cast<int>(items.size()) + st.px(8));
  const cv::Rect& r = L.plot;
  const int inset = st.px(8);
  const int right = r.x + r.width - box.width - inset, lower = r.y + r.height - box.height - inset;
  const std::array<cv::Point, 4> corners = {cv::Point(right, r.y + inset), cv::Point(r.x + inset, r.y + inset),
                                            cv::Point(right, lower), cv::Point(r.x + inset, lower)};
  std::size_t best = 0, best_hidden = SIZE_MAX;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const cv::Rect area(corners[c], box);
    std::size_t hidden = 0;
    for (const auto& sr : runs)
      for (const auto& run : sr)
        for (const cv::Point& q : run) hidden += area.contains({q.x >> kShift, q.y >> kShift}) ? 1 : 0;
    if (hidden < best_hidden) best_hidden = hidden, best = c;
  }
  const cv::Rect area(corners[best], box);
  cv::rectangle(img, area, kWhite, cv::FILLED);
  cv::rectangle(img, area, cv::Scalar(180, 180, 180), 1);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Series& s = *items[i];
    const int cy = area.y + st.px(4) + row_h * static_cast<int>(i) + row_h / 2;
    const int x0 = area.x + st.px(8);
    if (s.style != SeriesStyle::kMarkers)
      cv::line(img, {x0, cy}, {x0 + sample_w, cy}, bgr(s.colour), s.width_px > 0 ? s.width_px : std::max(1, st.px(2)),
               cv::LINE_AA);
    if (s.style != SeriesStyle::kLine)
      draw_marker(img, {(x0 + sample_w / 2) << kShift, cy << kShift}, s.colour,
                  std::min(marker_radius(s, 0, st), st.px(6)));
    put_text(img, s.label, {x0 + sample_w + st.px(8), cy + text_size("A", st.tick()).height / 2}, st.tick());
  }
}

// Ranges and layout of a plot; `min_left` lines up the axes of stacked panels.
Layout plan_plot(const LinePlot& p, cv::Rect area, const Style& st, int min_left) {
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& s : p.series())
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (finite(s.x[i], s.y[i])) {
        x_lo = std::min(x_lo, s.x[i]), x_hi = std::max(x_hi, s.x[i]);
        y_lo = std::min(y_lo, s.y[i]), y_hi = std::max(y_hi, s.y[i]);
      }
  const bool has_data = x_lo <= x_hi;
  Layout L = layout_plot(p, area, has_data ? padded(x_lo, x_hi) : Range{0, 1},
                         has_data ? padded(y_lo, y_hi) : Range{0, 1}, st, min_left);
  L.has_data = has_data;
  return L;
}

void draw_plot(cv::Mat& img, cv::Rect area, const LinePlot& p, const Style& st, const Layout& L) {
  draw_axes(img, p, area, L, st);
  if (!L.has_data) {
    const cv::Size ts = text_size("no data", st.label());
    put_text(img, "no data", {L.plot.x + (L.plot.width - ts.width) / 2, L.plot.y + L.plot.height / 2}, st.label());
  }
  std::vector<Runs> runs;
  for (const auto& s : p.series()) runs.push_back(series_runs(s, L));
  for (std::size_t i = 0; i < runs.size(); ++i) draw_series(img, p.series()[i], runs[i], L, st);
  draw_legend(img, p, L, runs, st);
}


void check_size(int width_px, int height_px) {
  if (width_px < 200 || height_px < 150)
    throw std::invalid_argument("plot size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                                " is below 200x150");
}

}  // namespace

AxisTicks nice_ticks(double lo, double hi, int target) {
  AxisTicks t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  t.step = (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
  t.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(t.step) + 1e-9)));
  for (double k = std::ceil(lo / t.step - 1e-9); k <= std::floor(hi / t.step + 1e-9); ++k)
    t.values.push_back(std::abs(k) < 0.5 ? 0.0 : k * t.step);  // no "-0.0"
  return t;
}

LinePlot::LinePlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

LinePlot& LinePlot::add(Series series) {
  if (series.x.size() != series.y.size())
    throw std::invalid_argument("LinePlot::add: series '" + series.label + "' has " + std::to_string(series.x.size()) +
                                " x and " + std::to_string(series.y.size()) + " y values");
  series_.push_back(std::move(series));
  return *this;
}

LinePlot& LinePlot::add_line(std::vector<double> x, std::vector<double> y, Rgb colour, std::string label) {
  return add({std::move(x), std::move(y), colour, std::move(label), SeriesStyle::kLine});
}

LinePlot& LinePlot::add_markers(std::vector<double> x, std::vector<double> y, Rgb colour, std::string label) {
  return add({std::move(x), std::move(y), colour, std::move(label), SeriesStyle::kMarkers});
}

void LinePlot::save(const std::string& path, int width_px, int height_px) const {
  check_size(width_px, height_px);
  cv::Mat img(height_px, width_px, CV_8UC3, kWhite);
  const Style st{std::clamp(std::min(width_px / 900.0, height_px / 650.0), 0.7, 2.0)};
  const cv::Rect area(0, 0, width_px, height_px);
  draw_plot(img, area, *this, st, plan_plot(*this, area, st, 0));
  write_png_atomic(path, img);
}

void save_panels(const std::vector<LinePlot>& panels, int cols, const std::string& path, int width_px,
                 int height_px, const std::string& title) {
  if (panels.empty()) throw std::invalid_argument("save_panels: no panels");
  check_size(width_px, height_px);
  cols = std::clamp(cols, 1, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  cv::Mat img(height_px, width_px, CV_8UC3, kWhite);
  // Panels side by side are narrower than a single plot: shrink text a little, not in proportion.
  const Style st{std::clamp(width_px / (900.0 * (cols == 1 ? 1.0 : 0.75 * cols)), 0.7, 1.4)};
  int top = 0;
  if (!title.empty()) {
    const cv::Size ts = text_size(title, st.title() * 1.15, 2);
    put_text(img, title, {(width_px - ts.width) / 2, st.px(14) + ts.height}, st.title() * 1.15, 2);
    top = ts.height + st.px(22);
  }
  const int cell_w = width_px / cols, cell_h = (height_px - top) / rows;
  auto cell = [&](std::size_t i) {
    return cv::Rect(static_cast<int>(i) % cols * cell_w, top + static_cast<int>(i) / cols * cell_h, cell_w, cell_h);
  };
  std::vector<int> left(static_cast<std::size_t>(cols), 0);  // widest left margin per column
  for (std::size_t i = 0; i < panels.size(); ++i) {
    int& l = left[i % static_cast<std::size_t>(cols)];
    l = std::max(l, plan_plot(panels[i], cell(i), st, 0).plot.x - cell(i).x);
  }
  for (std::size_t i = 0; i < panels.size(); ++i)
    draw_plot(img, cell(i), panels[i], st, plan_plot(panels[i], cell(i), st, left[i % static_cast<std::size_t>(cols)]));
  write_png_atomic(path, img);
}

}  // namespace humanpt::report
