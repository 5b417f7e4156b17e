#pragma once
// Files of the path clean-up: recorded states in, cleaned path CSV, segments JSON, table, PNG out.
#include <humanpt/errors.hpp>
#include <humanpt/path/path.hpp>

#include <string>
#include <vector>

namespace humanpt::path {

enum class PathSource { kAuto, kTip, kG };

struct LoadedPath {
  RawPath raw;
  bool tip = false;  ///< true: X_WP (tip) columns were used, else X_WG
};

/// Reads a states.csv (report::read_records) and takes X_WP where the file has tip values (kAuto),
/// else X_WG; rows without that state (TOB lost) are skipped.
/// @throws InputError "<path>:<line>: ..." for a bad line (read_records), a NaN or infinite value
/// (column named), "<path>: ..." for fewer than `min_points` usable rows or a missing tip.
LoadedPath load_path(const std::string& file, PathSource source = PathSource::kAuto, int min_points = 5);

/// CSV: the header s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,segment and the rows (no comment
/// lines); frame W, angle convention and the columns in the sidecar "<file>-metadata.json".
/// @throws InputError naming the file if it cannot be written.
void write_path_csv(const std::string& file, const std::vector<PathSample>& path, bool tip);
/// JSON array of segments: kind, first/last sample, s_start_mm, s_end_mm, max_error_mm and, for a
/// line start_mm/end_mm, for an arc centre_mm, normal, u_axis, radius_mm, start/end_angle_deg.
void write_segments_json(const std::string& file, const std::vector<Segment>& segments);
/// Fixed-width table of the segments (one line each, with a header).
std::string segment_table(const std::vector<Segment>& segments);
/// PNG, two panels: raw (outliers marked) vs cleaned path in the plane of the two axes that vary
/// most (equal aspect), and the third axis against the first; breakpoints marked.
void write_path_plot(const std::string& file, const RawPath& raw, const CleanResult& result);

}  // namespace humanpt::path
