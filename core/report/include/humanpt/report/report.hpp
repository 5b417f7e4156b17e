#pragma once
// Comparison of our error statistics with the paper's tables: a text table for the console and a
// metrics JSON for scripts. The paper's table is chosen by experiment name (see paper_tables.hpp).
#include <humanpt/report/error_stats.hpp>

#include <map>
#include <optional>
#include <string>

namespace humanpt::report {

/// paper / ours: > 1 means our error is smaller. +inf if ours is 0 and the paper's is not; NaN if both 0.
double improvement_ratio(double paper, double ours);

/// Text table for one experiment: rows ME, MAE, MaxE, SD x columns x y z yaw pitch roll; under each of
/// our rows the paper's value ("-" where the paper gives none) and, for MAE and MaxE, the ratio
/// r = paper/ours shown as "3.2x better" (r >= 1) or "2.0x worse" (1/r). Without a paper table for
/// `experiment` only our values are shown. Ends with a path-deviation line when given. Ends in '\n'.
/// `reference` names what the errors are taken from, in the heading ("measured - <reference>").
std::string format_error_table(const std::string& experiment, const ErrorTable& ours,
                               const std::optional<DistanceSummary>& path_deviation = std::nullopt,
                               const std::string& reference = "truth");

/// Free numeric fields for the "extra" object (e.g. "losses", "mean_speed_mm_s"); integral values are
/// written as JSON integers.
using MetricsExtra = std::map<std::string, double>;
/// Free text fields for the "run" object (e.g. "end_reason": "signal").
using MetricsText = std::map<std::string, std::string>;

/// Writes a JSON object with keys:
///   "experiment", "state" ("X_WG" or "X_WP"), "samples", "units" ({"position": "mm", "angle": "deg"}),
///   "sd": "sample (n-1)",
///   "table": {"ME"|"MAE"|"MaxE"|"SD": {"x"|"y"|"z"|"yaw"|"pitch"|"roll": number}},
///   "paper": same shape, only the rows the paper gives, plus "table_number" (absent for an unknown experiment),
///   "improvement": {"MAE"|"MaxE": {axis: paper/ours, null when not finite}} (with "paper"),
///   "path_deviation": {"mean_mm", "max_mm", "rms_mm", "count"} (when given),
///   "extra": {key: number},
///   "run": {key: text} (when given: how the run ended).
/// @throws InputError naming the path if it cannot be written.
void write_metrics_json(const std::string& path, const std::string& experiment, const ErrorTable& ours,
                        const std::optional<DistanceSummary>& path_deviation = std::nullopt,
                        const MetricsExtra& extra = {}, const MetricsText& text = {});

}  // namespace humanpt::report
