#pragma once
// What a CSV's columns mean, in a JSON file beside it, so that the CSV itself is only a header row and
// data rows: pandas.read_csv(path) and numpy.genfromtxt(path, delimiter=",", names=True) load it with
// their default arguments. The sidecar is named after the W3C "CSV on the Web" convention,
// "<file>.csv-metadata.json" (states.csv -> states.csv-metadata.json).
#include <string>
#include <utility>
#include <vector>

namespace humanpt::report {

/// The frame and angle convention every HumanPT CSV uses (PSVS_MODEL.md).
inline constexpr const char* kAngleConvention = "degrees; R = Rz(yaw) Ry(pitch) Rx(roll) (Z-Y-X Euler angles)";

/// One sidecar: the file it describes, what it holds, the frame of its poses and a sentence per column
/// (in file order; units are in the column names: _mm, _deg, _s, _px).
struct CsvDescription {
  std::string what;                                            ///< one line: what the rows are
  std::string frame;                                           ///< e.g. "W (the cell's world frame)"; may be empty
  std::string metadata;                                        ///< experiment, config, date, ...; may be empty
  std::vector<std::pair<std::string, std::string>> columns;    ///< name, description
};

/// "<csv_path>-metadata.json".
std::string sidecar_path(const std::string& csv_path);

/// Writes the sidecar of `csv_path` atomically (write_file_atomic): {"url", "description", "frame",
/// "angles", "metadata", "tableSchema": {"columns": [{"name", "dc:description"}, ...]}}.
/// @throws InputError naming the sidecar's path if it cannot be written.
void write_csv_sidecar(const std::string& csv_path, const CsvDescription& d);

/// A sentence for a recorded state column ("x_mm", "true_yawp_deg", "path_roll_deg", "t_s", ...), or ""
/// for a name it does not know.
std::string describe_state_column(const std::string& name);

}  // namespace humanpt::report
