// The paper's figures (Figs. 7-9) from recorded rows: spatial paths, states and errors vs sample.
#include <humanpt/report/error_stats.hpp>
#include <humanpt/report/plot.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace humanpt::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kAxisTitles[6] = {"x", "y", "z", "yaw", "pitch", "roll"};
const char* const kAxisUnits[6] = {"mm", "mm", "mm", "deg", "deg", "deg"};

constexpr Rgb kTruthLine{20, 20, 20};
using States = std::vector<std::optional<StateVector>>;

// One axis of a state over the rows; NaN where the state is absent (drawn as a gap).
std::vector<double> axis(const States& states, std::size_t i) {
  std::vector<double> v;
  v.reserve(states.size());
  for (const auto& s : states) v.push_back(s ? s->as_array()[i] : kNaN);
  return v;
}

// Makes an angle series continuous, so that a roll near 180 deg does not jump across the plot.
void unwrap(std::vector<double>& deg, const std::vector<double>* reference) {
  double prev = kNaN;
  for (std::size_t k = 0; k < deg.size(); ++k) {
    if (!std::isfinite(deg[k])) continue;
    const double ref = reference && std::isfinite((*reference)[k]) ? (*reference)[k] : prev;
    if (std::isfinite(ref)) deg[k] = ref + wrap_angle_deg(deg[k] - ref);
    prev = deg[k];
  }
}

bool any(const States& states) {
  for (const auto& s : states)
    if (s) return true;
  return false;
}

// True if every finite (x, y) point is the same: a static target, drawn as one marker.
bool stationary(const std::vector<double>& x, const std::vector<double>& y) {
  double x0 = kNaN, y0 = kNaN;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    if (!std::isfinite(x0)) x0 = x[k], y0 = y[k];
    if (std::abs(x[k] - x0) > 1e-9 || std::abs(y[k] - y0) > 1e-9) return false;
  }
  return true;
}

std::string axis_label(std::size_t i) { return std::string(kAxisTitles[i]) + " (" + kAxisUnits[i] + ")"; }

}  // namespace

std::vector<std::string> write_paper_figures(const std::vector<RecordRow>& rows, const std::string& out_dir,
                                             const std::string& prefix, const FigureOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create directory: " + ec.message());

  States measured, truth;
  std::vector<double> sample;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    measured.push_back(options.use_tip ? rows[k].X_WP : rows[k].X_WG);
    truth.push_back(options.use_tip ? rows[k].true_X_WP : rows[k].true_X_WG);
    sample.push_back(static_cast<double>(k));
  }
  const bool has_truth = any(truth);
  std::vector<std::vector<double>> m(6), t(6);  // per axis, angles unwrapped
  for (std::size_t i = 0; i < 6; ++i) {
    m[i] = axis(measured, i);
    t[i] = axis(truth, i);
    if (i >= 3) unwrap(t[i], nullptr), unwrap(m[i], &t[i]);
  }
  const std::string frame = !options.subject.empty() ? options.subject : options.use_tip ? "tip P" : "TOB G";
  const std::string& ref = options.reference;
  const std::string from = options.data_file.empty() ? "" : " (" + fs::path(options.data_file).filename().string() + ")";
  // Measured first, truth over it as a thin dark line: both stay visible where they coincide.
  auto overlay = [&](LinePlot& plot, std::size_t ix, std::size_t iy, SeriesStyle measured_style) {
    const std::vector<double>& tx = ix < 6 ? t[ix] : sample;
    const std::vector<double>& mx = ix < 6 ? m[ix] : sample;
    plot.add({mx, m[iy], palette::kBlue, "measured", measured_style, 2});
    if (!has_truth) return;
    if (ix < 6 && stationary(tx, t[iy])) plot.add({tx, t[iy], palette::kOrange, ref, SeriesStyle::kMarkers, 0, 7});
    else plot.add({tx, t[iy], kTruthLine, ref, SeriesStyle::kLine, 1});
  };
  std::vector<std::string> written;
  auto out = [&](const std::string& name) { return (fs::path(out_dir) / (prefix + "_" + name + ".png")).string(); };

  // The path in its own plane: the two position axes with the largest range (x-z for the trapezium).
  std::array<double, 3> range{};
  for (std::size_t i = 0; i < 3; ++i) {
    double lo = kNaN, hi = kNaN;
    for (const auto* series : {&m[i], &t[i]})
      for (double v : *series)
        if (std::isfinite(v)) lo = std::isfinite(lo) ? std::min(lo, v) : v, hi = std::isfinite(hi) ? std::max(hi, v) : v;
    range[i] = std::isfinite(lo) ? hi - lo : 0;
  }
  std::size_t drop = 0;  // the axis with the smallest range
  for (std::size_t i = 1; i < 3; ++i)
    if (range[i] < range[drop]) drop = i;
  const std::size_t ax = drop == 0 ? 1 : 0, ay = drop == 2 ? 1 : 2;
  LinePlot plane(frame + " path in its plane: " + kAxisTitles[ay] + " vs " + kAxisTitles[ax] + from, axis_label(ax),
                 axis_label(ay));
  overlay(plane, ax, ay, SeriesStyle::kMarkers);
  plane.set_equal_aspect(true).save(out("plane"));
  written.push_back(out("plane"));

  // Spatial paths: measured samples as markers (noise around a static target would be a scribble).
  LinePlot yx(frame + " path in W: y vs x" + from, "x (mm)", "y (mm)");
  overlay(yx, 0, 1, SeriesStyle::kMarkers);
  yx.set_equal_aspect(true).save(out("y_vs_x"));
  written.push_back(out("y_vs_x"));

  LinePlot zy(frame + " path in W: z vs y" + from, "y (mm)", "z (mm)");
  overlay(zy, 1, 2, SeriesStyle::kMarkers);
  zy.save(out("z_vs_y"));
  written.push_back(out("z_vs_y"));

  // States vs sample: one panel per axis, each with its own range (x, y, z differ by ~1 m).
  const std::pair<const char*, std::size_t> groups[] = {{"position", 0}, {"angles", 3}};
  for (const auto& [name, first] : groups) {
    std::vector<LinePlot> panels;
    for (std::size_t i = first; i < first + 3; ++i) {
      LinePlot p("", i == first + 2 ? "recorded sample" : "", axis_label(i));
      overlay(p, 6, i, SeriesStyle::kLine);
      p.set_legend(i == first);
      panels.push_back(std::move(p));
    }
    save_panels(panels, 1, out(name), 900, 900,
                frame + (first == 0 ? " position in W vs sample" : " angles (yaw, pitch, roll) vs sample") + from);
    written.push_back(out(name));
  }

  if (!has_truth) return written;
  std::vector<LinePlot> panels;
  for (std::size_t i = 0; i < 6; ++i) {  // x y z down the left column, angles down the right
    const std::size_t a = i % 2 == 0 ? i / 2 : 3 + i / 2;
    std::vector<double> e(sample.size());
    double sum_abs = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      e[k] = a < 3 ? m[a][k] - t[a][k] : wrap_angle_deg(m[a][k] - t[a][k]);  // NaN stays NaN: a gap
      if (std::isfinite(e[k])) sum_abs += std::abs(e[k]), ++n;
    }
    char title[64];
    std::snprintf(title, sizeof title, "%s error, MAE %.4g %s", kAxisTitles[a], n ? sum_abs / n : kNaN, kAxisUnits[a]);
    LinePlot p(title, i >= 4 ? "recorded sample" : "", std::string("e_") + kAxisTitles[a] + " (" + kAxisUnits[a] + ")");
    p.add({sample, e, palette::kVermilion, "", SeriesStyle::kLine});
    panels.push_back(std::move(p));
  }
  save_panels(panels, 2, out("errors"), 1200, 900, frame + " errors (measured - " + ref + ") vs sample" + from);
  written.push_back(out("errors"));
  return written;
}

}  // namespace humanpt::report
