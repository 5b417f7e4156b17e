#pragma once
// PNG line plots drawn with OpenCV (kept out of this header): nice axis ranges and ticks, grid,
// legend, equal aspect for spatial plots, several panels per image. Non-finite points break a line
// (lost samples show as gaps); a series whose points all coincide is drawn as a marker.
#include <humanpt/errors.hpp>
#include <humanpt/report/recorder.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace humanpt::report {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
/// A colour-blind-safe palette (Okabe-Ito) for series.
namespace palette {
inline constexpr Rgb kBlue{0, 114, 178};
inline constexpr Rgb kOrange{230, 159, 0};
inline constexpr Rgb kGreen{0, 158, 115};
inline constexpr Rgb kVermilion{213, 94, 0};
inline constexpr Rgb kPurple{204, 121, 167};
inline constexpr Rgb kGrey{90, 90, 90};
}  // namespace palette

enum class SeriesStyle { kLine, kMarkers, kLineAndMarkers };

struct Series {
  std::vector<double> x, y;  ///< same length; NaN/inf entries are skipped
  Rgb colour = palette::kBlue;
  std::string label;         ///< legend text; empty: not in the legend
  SeriesStyle style = SeriesStyle::kLine;
  int width_px = 0;          ///< line width; 0: 2 px, or 1 px for dense series (> 1 point per 3 px)
  int marker_px = 0;         ///< marker radius; 0: 3 px, or 2 px above 400 points; >= 5 gets an outline
};

/// Axis ticks: multiples of 1, 2 or 5 x 10^k inside [lo, hi].
struct AxisTicks {
  double step = 1;
  int decimals = 0;  ///< digits after the point needed to print the ticks
  std::vector<double> values;
};
/// About `target` ticks inside [lo, hi] (lo < hi).
AxisTicks nice_ticks(double lo, double hi, int target);

class LinePlot {
 public:
  explicit LinePlot(std::string title = "", std::string x_label = "", std::string y_label = "");

  /// @throws std::invalid_argument if x and y differ in length.
  LinePlot& add(Series series);
  LinePlot& add_line(std::vector<double> x, std::vector<double> y, Rgb colour, std::string label = "");
  LinePlot& add_markers(std::vector<double> x, std::vector<double> y, Rgb colour, std::string label = "");
  /// Same mm per pixel on both axes (for y vs x in space).
  LinePlot& set_equal_aspect(bool on) { equal_aspect_ = on; return *this; }
  LinePlot& set_legend(bool on) { legend_ = on; return *this; }

  /// Writes a PNG of width_px x height_px. @throws InputError naming the path if it cannot be written;
  /// std::invalid_argument for a size below 200 x 150.
  void save(const std::string& path, int width_px = 900, int height_px = 650) const;

  const std::string& title() const { return title_; }
  const std::string& x_label() const { return x_label_; }
  const std::string& y_label() const { return y_label_; }
  const std::vector<Series>& series() const { return series_; }
  bool equal_aspect() const { return equal_aspect_; }
  bool legend() const { return legend_; }

 private:
  std::string title_, x_label_, y_label_;
  std::vector<Series> series_;
  bool equal_aspect_ = false;
  bool legend_ = true;
};

/// Several plots as a grid of panels (row by row, `cols` per row) under a figure title, in one PNG.
/// @throws InputError naming the path if it cannot be written; std::invalid_argument for no panels.
void save_panels(const std::vector<LinePlot>& panels, int cols, const std::string& path, int width_px,
                 int height_px, const std::string& title = "");

struct FigureOptions {
  bool use_tip = false;        ///< plot the tip P (X_WP) instead of the TOB frame G (X_WG)
  std::string subject;         ///< what the measured rows are, in titles; "": "TOB G" or "tip P"
  std::string reference = "truth";  ///< what the reference rows are (legend, error titles): "truth", "path"
  std::string data_file;       ///< the CSV the figures are drawn from, named in each title ("" : none)
};

/// The paper's figures from recorded rows, written to out_dir (created if missing):
///   <prefix>_plane.png (the two axes with the largest range, equal aspect: the trapezium's x-z plane),
///   <prefix>_y_vs_x.png, <prefix>_z_vs_y.png  (measured and reference overlaid, y vs x at equal aspect),
///   <prefix>_position.png (x, y, z vs sample), <prefix>_angles.png (yaw, pitch, roll vs sample),
///   <prefix>_errors.png (per-axis error, measured - reference, vs sample; only written when some row has
///   a reference).
/// Returns the paths written. @throws InputError if a file cannot be written.
std::vector<std::string> write_paper_figures(const std::vector<RecordRow>& rows, const std::string& out_dir,
                                             const std::string& prefix, const FigureOptions& options = {});

}  // namespace humanpt::report
