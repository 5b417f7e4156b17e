#pragma once
// Tool-tip paths for replay: read from a recorded states.csv (xp_mm..rollp_deg, the measured tip X_WP)
// or from a cleaned path CSV (s_mm or t_s, then x_mm..roll_deg).
#include <humanpt/geometry.hpp>

#include <string>
#include <vector>

namespace humanpt::calibration {

struct PathSample {
  double key = 0;     ///< t_s or s_mm as in the file (only its order is used)
  StateVector X_WP;   ///< tip pose in W, mm / deg
};

/// Reads a path CSV. The header must have t_s or s_mm and either xp_mm..rollp_deg (preferred: a
/// recorded run's tip columns) or x_mm..roll_deg. Lines starting with '#' and blank lines are skipped;
/// rows whose six tip columns are all empty (TOB lost) are skipped.
/// @throws InputError "<path>: ..." for an unreadable file or a missing column (named), and
/// "<path>:<line>: ..." for a wrong field count or a non-numeric, non-finite or out-of-range value
/// (column, text and the expected range named; positions +-kMaxCoordinate_mm, angles +-kMaxAngle_deg).
std::vector<PathSample> read_path_csv(const std::string& path);

}  // namespace humanpt::calibration
