// PNG plots of the calibration (plots.hpp).
#include <humanpt/camera_calibration/plots.hpp>

#include <humanpt/report/png_file.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace humanpt::calib {
namespace {

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5, cv::Scalar colour = {0, 0, 0}) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}

// A value that may be huge (a lens near its fold) in a short form.
std::string pretty(double v) {
  if (v < 1000) return fmt(v, 3);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", v);
  return buf;
}

// The plot scale of an image-shaped plot (its longer side at most 1000 px) and its white canvas, the image's
// area below a title band of `header_px`.
double image_scale(const CameraModel& c) { return std::min(1.0, 1000.0 / std::max(c.width, c.height)); }
cv::Mat image_canvas(const CameraModel& c, int header_px) {
  const double s = image_scale(c);
  return cv::Mat(int(c.height * s) + header_px, int(c.width * s), CV_8UC3, cv::Scalar(255, 255, 255));
}

// A contour step of 1, 2 or 5 times a power of ten, at least `raw`.
double nice_step(double raw) {
  const double p10 = std::pow(10, std::floor(std::log10(raw)));
  return raw / p10 < 2 ? 2 * p10 : raw / p10 < 5 ? 5 * p10 : 10 * p10;
}

// The title band above the image area of the distortion and uncertainty plots (three lines of text), px.
constexpr int kTitleBand = 58;

void arrow(cv::Mat& img, cv::Point2d from, cv::Point2d to, cv::Scalar colour) {
  cv::arrowedLine(img, from, to, colour, 1, cv::LINE_AA, 0, 0.25);
}

}  // namespace

void plot_view_rms(const std::string& path, const CalibrationResult& r) {
  const int n = std::max<int>(1, int(r.views.size()));
  const int W = std::max(640, 80 + 22 * n), H = 420, x0 = 60, y0 = 360, top = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double vmax = 1e-3;
  for (const auto& v : r.views) vmax = std::max(vmax, v.rms_px);
  vmax *= 1.15;
  text(img, "Per-view RMS reprojection error (px); blue used, red rejected", {10, 25}, 0.6);
  cv::line(img, {x0, y0}, {W - 10, y0}, {0, 0, 0});
  cv::line(img, {x0, y0}, {x0, top}, {0, 0, 0});
  for (int k = 0; k <= 4; ++k) {
    const int y = y0 - int((y0 - top) * k / 4.0);
    cv::line(img, {x0 - 4, y}, {x0, y}, {0, 0, 0});
    text(img, fmt(vmax * k / 4, 2), {5, y + 4}, 0.4);
  }
  const double bw = double(W - x0 - 20) / n;
  for (size_t i = 0; i < r.views.size(); ++i) {
    const auto& v = r.views[i];
    const int xa = x0 + 4 + int(i * bw), xb = x0 + int((i + 1) * bw) - 2;
    const int h = int((y0 - top) * v.rms_px / vmax);
    cv::rectangle(img, {xa, y0 - h}, {xb, y0 - 1}, v.used ? cv::Scalar(200, 120, 40) : cv::Scalar(40, 40, 220), cv::FILLED);
    if (n <= 40 || i % 2 == 0) text(img, std::to_string(i), {xa, y0 + 15}, 0.35);
  }
  const int yr = y0 - int((y0 - top) * r.rms_px / vmax);
  cv::line(img, {x0, yr}, {W - 10, yr}, {0, 150, 0}, 1, cv::LINE_AA);
  text(img, "overall " + fmt(r.rms_px, 3) + " px", {W - 170, yr - 5}, 0.45, {0, 120, 0});
  text(img, "view index (report lists the names)", {x0, H - 15}, 0.45);
  report::write_png_atomic(path, img);
}

void plot_residuals(const std::string& path, const CalibrationResult& r) {
  const CameraModel& c = r.camera;
  const double scale_img = image_scale(c);
  cv::Mat img = image_canvas(c, 40);
  const int W = img.cols, H = img.rows;
  std::vector<double> mags;
  for (const auto& p : r.residuals) mags.push_back(std::hypot(p.residual_px.x, p.residual_px.y));
  double med = 1e-3;
  if (!mags.empty()) {
    std::nth_element(mags.begin(), mags.begin() + long(mags.size() / 2), mags.end());
    med = std::max(1e-3, mags[mags.size() / 2]);
  }
  const double gain = 12.0 / med;  // the median residual drawn 12 px long (before the image scale)
  cv::rectangle(img, {0, 40}, {W - 1, H - 1}, {0, 0, 0});
  for (const auto& p : r.residuals) {
    const cv::Point2d a(p.observed_px.x * scale_img, p.observed_px.y * scale_img + 40);
    const cv::Point2d b = a + cv::Point2d(p.residual_px.x, p.residual_px.y) * (gain * scale_img);
    cv::circle(img, a, 1, {120, 120, 120}, cv::FILLED);
    arrow(img, a, b, {180, 60, 20});
  }
  text(img, "Residuals (observed - projected) over the image", {8, 17}, 0.5);
  text(img, "arrows x" + fmt(gain, 0) + ", median residual " + fmt(med, 3) + " px", {8, 35}, 0.45);
  report::write_png_atomic(path, img);
}

void plot_distortion(const std::string& path, const CameraModel& c) {
  const double s = image_scale(c);
  cv::Mat img = image_canvas(c, kTitleBand);
  const int W = img.cols, H = img.rows;
  // Displacement magnitude per pixel of the plot: where the lens moves the pinhole image of a ray.
  cv::Mat1f mag(H - kTitleBand, W);
  cv::Mat1b folded(H - kTitleBand, W, uchar(0));
  double mmax = 0;
  for (int j = 0; j < mag.rows; ++j)
    for (int i = 0; i < mag.cols; ++i) {
      const double u = i / s, v = j / s;
      const std::optional<cv::Point2d> ray = c.unproject_valid({u, v});
      if (!ray) {  // the lens folds back here: no displacement to show
        folded(j, i) = 255, mag(j, i) = 0;
        continue;
      }
      const double pu = c.cx + c.fx * ray->x, pv = c.cy + c.fy * ray->y;
      mag(j, i) = float(std::hypot(u - pu, v - pv));
      mmax = std::max(mmax, double(mag(j, i)));
    }
  for (int j = 0; j < mag.rows; ++j)  // the folded part takes the largest value, so no contour runs along its edge
    for (int i = 0; i < mag.cols; ++i)
      if (folded(j, i)) mag(j, i) = float(mmax);
  // Contour levels at "nice" steps.
  const double step = nice_step(std::max(mmax / 8, 1e-3));
  cv::Mat shade;
  cv::Mat1b m8;
  mag.convertTo(m8, CV_8U, mmax > 0 ? 200.0 / mmax : 0);
  cv::applyColorMap(255 - m8, shade, cv::COLORMAP_BONE);
  shade.copyTo(img(cv::Rect(0, kTitleBand, W, H - kTitleBand)));
  img(cv::Rect(0, kTitleBand, W, H - kTitleBand)).setTo(cv::Scalar(150, 150, 230), folded);
  const double folded_share = cv::countNonZero(folded) / double(folded.total());
  for (double level = step; level < mmax; level += step) {
    cv::Mat1b above = mag > level;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(above, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE, {0, kTitleBand});
    cv::drawContours(img, contours, -1, {0, 100, 200}, 1, cv::LINE_AA);
    for (const auto& ct : contours)
      if (ct.size() > 20) text(img, fmt(level, level < 1 ? 2 : 0), ct[ct.size() / 2], 0.35, {0, 60, 160});
  }
  // The arrows on an 11 x 9 grid, scaled so that the 90th percentile of their lengths is 5 % of the plot:
  // near a fold the displacement runs away, and scaling to its largest would leave the rest invisible.
  std::vector<std::pair<cv::Point2d, cv::Point2d>> arrows;  // measured pixel, displacement (px)
  std::vector<double> lengths;
  for (int j = 0; j <= 8; ++j)
    for (int i = 0; i <= 10; ++i) {
      const double u = i * (c.width - 1) / 10.0, v = j * (c.height - 1) / 8.0;
      const std::optional<cv::Point2d> ray = c.unproject_valid({u, v});
      if (!ray) continue;
      const cv::Point2d d = cv::Point2d(u, v) - cv::Point2d(c.cx + c.fx * ray->x, c.cy + c.fy * ray->y);
      arrows.push_back({{u, v}, d});
      lengths.push_back(std::hypot(d.x, d.y));
    }
  std::sort(lengths.begin(), lengths.end());
  const double p90 = lengths.empty() ? 0 : lengths[size_t(0.9 * double(lengths.size() - 1))];
  const double gain = p90 > 0 ? 0.05 * std::max(W, H) / (p90 * s) : 1.0;  // plot px per displacement px, before s
  for (const auto& [at, d] : arrows) {
    // At the measured pixel, along the lens's displacement (pinhole -> measured); at most twice the 90th
    // percentile's length.
    const double len = std::hypot(d.x, d.y), clip = len > 2 * p90 && len > 0 ? 2 * p90 / len : 1.0;
    const cv::Point2d a(at.x * s, at.y * s + kTitleBand);
    cv::Point2d b = a + d * (gain * s * clip);
    b.x = std::clamp(b.x, 0.0, W - 1.0), b.y = std::clamp(b.y, double(kTitleBand), H - 1.0);  // not over the title
    arrow(img, a, b, {30, 30, 200});
  }
  text(img, "Lens distortion field (pinhole -> measured)", {8, 17}, 0.5);
  text(img, "arrows x" + fmt(gain * s, 1) + " at the measured pixel; contours: displacement in px (max " + fmt(mmax, 1) + ")",
       {8, 35}, 0.45);
  if (folded_share > 0)
    text(img, "red: the lens model folds back there, no ray (" + fmt(100 * folded_share, 1) + " % of the image)", {8, 52}, 0.45,
         {0, 0, 170});
  report::write_png_atomic(path, img);
}

void plot_projection_uncertainty(const std::string& path, const CalibrationResult& r) {
  const CameraModel& c = r.camera;
  const double s = image_scale(c);
  cv::Mat img = image_canvas(c, kTitleBand);
  const int W = img.cols, H = img.rows;
  const ProjectionUncertainty pu = projection_uncertainty(c, r.covariance);  // the report's grid
  // The grid's values on the plot's pixels (bilinear between grid points).
  // The colours span the smallest value to the 98th percentile (a lens that runs away near a fold would
  // otherwise leave one colour for the rest); folded cells (NaN) are drawn red.
  std::vector<double> ok;
  for (double v : pu.grid_px)
    if (std::isfinite(v)) ok.push_back(v);
  std::sort(ok.begin(), ok.end());
  const double lo = ok.empty() ? 0 : ok.front();
  const double hi = std::max(ok.empty() ? 0 : ok[size_t(0.98 * double(ok.size() - 1))], lo + 1e-6);
  cv::Mat1f grid(pu.rows, pu.cols);
  cv::Mat1b folded_grid(pu.rows, pu.cols, uchar(0));
  for (int j = 0; j < pu.rows; ++j)
    for (int i = 0; i < pu.cols; ++i) {
      const double v = pu.grid_px[size_t(j * pu.cols + i)];
      grid(j, i) = float(std::isfinite(v) ? std::min(v, hi) : hi);
      folded_grid(j, i) = std::isfinite(v) ? 0 : 255;
    }
  cv::Mat1f mag;
  cv::resize(grid, mag, cv::Size(W, H - kTitleBand), 0, 0, cv::INTER_LINEAR);
  cv::Mat1b folded;
  cv::resize(folded_grid, folded, cv::Size(W, H - kTitleBand), 0, 0, cv::INTER_NEAREST);
  cv::Mat1b m8;
  mag.convertTo(m8, CV_8U, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
  cv::Mat shade;
  cv::applyColorMap(m8, shade, cv::COLORMAP_VIRIDIS);
  shade.copyTo(img(cv::Rect(0, kTitleBand, W, H - kTitleBand)));
  img(cv::Rect(0, kTitleBand, W, H - kTitleBand)).setTo(cv::Scalar(150, 150, 230), folded);
  const double step = nice_step(std::max((hi - lo) / 6, 1e-4));
  for (double level = std::ceil(lo / step) * step; level < hi - 1e-9 * hi; level += step) {
    cv::Mat1b above = mag > level;
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(above, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE, {0, kTitleBand});
    cv::drawContours(img, contours, -1, {255, 255, 255}, 1, cv::LINE_AA);
    for (const auto& ct : contours)
      if (ct.size() > 20) text(img, fmt(level, level < 0.1 ? 3 : 2), ct[ct.size() / 2], 0.4, {255, 255, 255});
  }
  for (const auto& p : r.residuals) cv::circle(img, {int(p.observed_px.x * s), int(p.observed_px.y * s) + kTitleBand}, 1, {0, 0, 0}, cv::FILLED);
  // Kept 8 px inside the plot so a corner's marker shows whole.
  const cv::Point worst(std::clamp(int(pu.worst_px.x * s), 8, W - 9), std::clamp(int(pu.worst_px.y * s) + kTitleBand, kTitleBand + 8, H - 9));
  cv::drawMarker(img, worst, {0, 0, 255}, cv::MARKER_TILTED_CROSS, 16, 2);
  text(img, "Projection uncertainty (RMS px, from the covariance); dots: points used", {8, 17}, 0.5);
  const bool saturated = pu.max_px > hi * (1 + 1e-9);
  text(img, "median " + fmt(pu.median_px, 3) + " px, largest " + pretty(pu.max_px) + " px (red cross); contours every " +
                fmt(step, step < 0.01 ? 4 : 3) + " px",
       {8, 35}, 0.45);
  std::string third;
  if (saturated) third = "colours stop at " + fmt(hi, 3) + " px";
  if (pu.folded_fraction > 0)
    third += (third.empty() ? "" : "; ") + std::string("red: the lens model folds back, no ray (") +
             fmt(100 * pu.folded_fraction, 1) + " % of the image)";
  if (!third.empty()) text(img, third, {8, 52}, 0.45, pu.folded_fraction > 0 ? cv::Scalar(0, 0, 170) : cv::Scalar(0, 0, 0));
  report::write_png_atomic(path, img);
}

}  // namespace humanpt::calib
