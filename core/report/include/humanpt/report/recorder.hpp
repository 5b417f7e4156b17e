#pragma once
// Recording of state vectors to CSV, one line per recorded cycle, flushed line by line so that an
// interrupted run (Ctrl-C, crash, kill) keeps everything but the line being written.
#include <humanpt/errors.hpp>
#include <humanpt/geometry.hpp>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace humanpt::report {

/// One recorded state. Frames in W, mm and degrees (PSVS_MODEL.md). Absent values are written as
/// empty fields: X_WG when the TOB is lost, truth when it is unknown (real robot).
struct RecordRow {
  double t_s = 0;                         ///< time since the start of the run, s
  std::uint64_t cycle = 0;                ///< servo cycle index
  int n_sources = 0;                      ///< light sources found this cycle (0-3); -1 = unknown
  std::string flags;                      ///< e.g. "ok", "partial|returning": '|'-joined, no ',' or newline
  std::optional<StateVector> X_WG;        ///< measured TOB frame G
  std::optional<StateVector> X_WP;        ///< measured driver tip P
  std::optional<StateVector> true_X_WG;   ///< ground truth of G, for scoring
  std::optional<StateVector> true_X_WP;   ///< ground truth of P
};

/// Column prefixes of the two state groups of a recording. A run records the measured state and the
/// simulator's truth ("", "true_"); a replay records the tool tip and the path it follows ("tool_",
/// "path_"), so that no column name says "true" for what is a target.
struct ColumnPrefixes {
  std::string measured;             ///< "" (x_mm, ...) or "tool_" (tool_x_mm, ...)
  std::string reference = "true_";  ///< "true_" or "path_"
};

/// Writes a state CSV: one header row, then data rows, nothing else, so that pandas.read_csv and
/// numpy.genfromtxt(names=True) read it with their default arguments:
///   t_s,cycle,n_sources,flags,x_mm,...,roll_deg,[xp_mm,...,rollp_deg,]true_x_mm,...,true_roll_deg[,true_xp_mm,...]
/// (with other prefixes: ColumnPrefixes). Units are in the names; the frame (W), the angle convention,
/// the metadata and a sentence per column are in the sidecar "<path>-metadata.json" (csv_sidecar.hpp).
/// Values are printed with %.6f. Each append() is one write followed by fflush: the data reach the
/// kernel (they survive the process dying) but are not fsync-ed (a power cut may lose the tail).
class StateRecorder {
 public:
  /// Opens (truncates) `path`, writes its sidecar and the header row. `with_tip` decides whether the
  /// tip columns (measured and reference) exist. @throws InputError naming the path (or the sidecar's)
  /// if it cannot be opened or written.
  StateRecorder(const std::string& path, bool with_tip, const std::string& metadata, const ColumnPrefixes& prefixes = {});
  ~StateRecorder();
  StateRecorder(const StateRecorder&) = delete;
  StateRecorder& operator=(const StateRecorder&) = delete;

  /// Writes one line and flushes it. Tip values are ignored when the file has no tip columns.
  /// @throws std::invalid_argument if row.flags contains ',', '"' or a newline;
  /// @throws InputError if the write fails (disk full): the file is cut back to its last whole row and
  /// every later append() throws too; std::logic_error after close().
  void append(const RecordRow& row);
  /// Closes the file (idempotent). @throws InputError if the final flush/close fails.
  void close();

  const std::string& path() const { return path_; }
  bool with_tip() const { return with_tip_; }
  std::uint64_t rows_written() const { return rows_written_; }

 private:
  std::string path_;
  bool with_tip_;
  std::FILE* file_ = nullptr;
  std::uint64_t rows_written_ = 0;
  long committed_bytes_ = 0;  // the header and the whole rows
  bool failed_ = false;
};

/// Metadata line for a recording: "experiment: <e>; config: <file>; date: <UTC ISO 8601>".
std::string recording_metadata(const std::string& experiment, const std::string& config_file);

/// Column names of a state CSV, in file order.
std::vector<std::string> record_columns(bool with_tip, const ColumnPrefixes& prefixes = {});

/// Reads a state CSV written by StateRecorder, or any CSV with at least the columns t_s and
/// x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg in any order (or tool_x_mm.. with path_x_mm.., a replay's
/// record: read into X_WG and true_X_WG); unknown columns are ignored; lines starting with '#' (the
/// files of earlier versions began with comment lines) and blank lines are skipped; no quoting. A group of six state columns that are
/// all empty gives an absent value. Missing optional columns: cycle = row index, n_sources = -1,
/// flags = "". Every number must be finite; positions within +-kMaxCoordinate_mm, angles within
/// +-kMaxAngle_deg (numbers.hpp). @throws InputError "<path>: ..." if the file cannot be read or has no
/// header, and "<path>:<line>: ..." for a missing required column (named), a non-numeric, non-finite,
/// out-of-range or partly empty value ("column 'x_mm': expected a number in [...], got '1e308'") or a
/// wrong field count.
std::vector<RecordRow> read_records(const std::string& path);

}  // namespace humanpt::report
