// The calibration's two PNGs, with the project's plotting (core/report).
#include <humanpt/cell_calibration/cell_files.hpp>
#include <humanpt/report/plot.hpp>

#include <cmath>

namespace humanpt::cellcal {

void plot_stations(const std::string& path, const BundleResult& fit) {
  std::vector<double> x, rms, mx, mm, deg;
  for (const auto& s : fit.stations) {
    x.push_back(s.station);
    rms.push_back(s.rms_px);
    mx.push_back(s.max_px);
    mm.push_back(s.tob_offset_mm);
    deg.push_back(s.tob_offset_deg);
  }
  using namespace report;
  LinePlot a("Residual per station (px)", "station", "px");
  a.add(Series{x, rms, palette::kBlue, "RMS", SeriesStyle::kLineAndMarkers});
  a.add(Series{x, mx, palette::kOrange, "largest", SeriesStyle::kLineAndMarkers});
  LinePlot b("TOB seen from each station vs. the fit", "station", "mm / deg");
  b.add(Series{x, mm, palette::kGreen, "position offset (mm)", SeriesStyle::kLineAndMarkers});
  b.add(Series{x, deg, palette::kVermilion, "orientation offset (deg)", SeriesStyle::kLineAndMarkers});
  save_panels({a, b}, 1, path, 900, 900, "calibrate-cell: stations");
}

void plot_residuals(const std::string& path, const BundleResult& fit) {
  std::vector<double> ur, vr, ul, vl;
  for (const auto& r : fit.residuals_px) {
    ur.push_back(r[0]);
    vr.push_back(r[1]);
    ul.push_back(r[2]);
    vl.push_back(r[3]);
  }
  using namespace report;
  LinePlot p("Blob-centre residuals, predicted - measured (px)", "du (px)", "dv (px)");
  p.add(Series{ur, vr, palette::kBlue, "right view", SeriesStyle::kMarkers});
  p.add(Series{ul, vl, palette::kOrange, "left view", SeriesStyle::kMarkers});
  p.set_equal_aspect(true);
  p.save(path, 800, 700);
}

}  // namespace humanpt::cellcal
