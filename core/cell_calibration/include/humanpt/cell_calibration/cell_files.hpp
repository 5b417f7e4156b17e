#pragma once
// The files of calibrate-cell (every one written to a temporary name and renamed when complete):
//   DIR/cell.yaml       `psvs:` (the whole section, calibrated), `cell: {fTc: [...]}` and `tob:` (the as-built
//                       layout in G as `sources`): a run config takes `psvs: {from: DIR/cell.yaml}` and copies
//                       the two lines of `cell` and `tob`;
//   DIR/reference.yaml  what check-cell compares with: the sources in W, the residual SD, the SDs;
//   DIR/report.txt      every parameter (nominal, ViSP's start, calibrated, SD; simulator: truth and error),
//                       per-station residuals, skipped stations, and how to read it;
//   DIR/stations.png    per-station RMS residual and TOB offset; DIR/residuals.png the residuals' scatter.
#include <humanpt/cell_calibration/calibrate.hpp>

#include <string>
#include <vector>

namespace humanpt::cellcal {

/// The report as text (also printed by the command).
std::string calibration_report(const CalibrationRun& run, const std::string& config_file);

/// Writes the five files into dir (created). @return the paths written.
/// @throws InputError naming the file that could not be written.
std::vector<std::string> write_calibration(const std::string& dir, const CalibrationRun& run, const std::string& config_file);

/// Reads DIR/reference.yaml. @throws InputError / ConfigError naming the file and the key.
CellReference read_reference(const std::string& dir);

/// The reference a config alone gives (its psvs and cell.fTc; no TOB in W).
CellReference reference_from_config(const Config& config);

/// The PNG plots. @throws InputError naming the file.
void plot_stations(const std::string& path, const BundleResult& fit);
void plot_residuals(const std::string& path, const BundleResult& fit);

}  // namespace humanpt::cellcal
