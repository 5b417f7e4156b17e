#include <humanpt/report/recorder.hpp>

#include <unistd.h>

#include <humanpt/numbers.hpp>
#include <humanpt/report/csv_sidecar.hpp>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace humanpt::report {
namespace {

// Column name stems of one state vector; the measured tip adds "p" to the stem ("xp_mm").
constexpr std::array<const char*, 6> kStems = {"x", "y", "z", "yaw", "pitch", "roll"};
constexpr std::array<const char*, 6> kUnits = {"mm", "mm", "mm", "deg", "deg", "deg"};

std::array<std::string, 6> group_columns(const std::string& prefix, const std::string& suffix) {
  std::array<std::string, 6> names;
  for (std::size_t i = 0; i < 6; ++i) names[i] = prefix + kStems[i] + suffix + "_" + kUnits[i];
  return names;
}

void append_state(std::string& line, const std::optional<StateVector>& s) {
  char buf[64];
  const auto a = s ? s->as_array() : std::array<double, 6>{};
  for (double v : a) {
    line += ',';
    if (!s) continue;
    std::snprintf(buf, sizeof buf, "%.6f", v);
    line += buf;
  }
}

}  // namespace

std::vector<std::string> record_columns(bool with_tip, const ColumnPrefixes& prefixes) {
  std::vector<std::string> cols = {"t_s", "cycle", "n_sources", "flags"};
  auto add = [&](const std::string& prefix, const std::string& suffix) {
    for (const auto& c : group_columns(prefix, suffix)) cols.push_back(c);
  };
  add(prefixes.measured, "");
  if (with_tip) add(prefixes.measured, "p");
  add(prefixes.reference, "");
  if (with_tip) add(prefixes.reference, "p");
  return cols;
}

std::string recording_metadata(const std::string& experiment, const std::string& config_file) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return "experiment: " + experiment + "; config: " + config_file + "; date: " + date;
}

StateRecorder::StateRecorder(const std::string& path, bool with_tip, const std::string& metadata,
                             const ColumnPrefixes& prefixes)
    : path_(path), with_tip_(with_tip) {
  const auto cols = record_columns(with_tip, prefixes);
  CsvDescription d;
  d.what = "one row per recorded servo cycle; empty fields: no value that cycle (TOB lost, no truth)";
  d.frame = "W (the cell's world frame, PSVS_MODEL.md)";
  d.metadata = metadata;
  for (const auto& c : cols) d.columns.emplace_back(c, describe_state_column(c));
  write_csv_sidecar(path, d);
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw InputError(path + ": cannot open for writing: " + std::strerror(errno));
  // Unbuffered: each line is handed to the kernel by its own fwrite, and nothing is left in a buffer
  // that a later fclose could write after the file was cut back (see append).
  std::setvbuf(file_, nullptr, _IONBF, 0);
  std::string head;
  for (std::size_t i = 0; i < cols.size(); ++i) head += (i ? "," : "") + cols[i];
  head += '\n';
  if (std::fputs(head.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    const int err = errno;
    std::fclose(file_);
    file_ = nullptr;
    std::remove(path.c_str());  // not even the header: leave no empty recording behind
    std::remove(sidecar_path(path).c_str());
    throw InputError(path + ": cannot write: " + std::strerror(err));
  }
  committed_bytes_ = static_cast<long>(head.size());
}

StateRecorder::~StateRecorder() {
  if (file_) std::fclose(file_);  // errors cannot be reported here; call close() to see them
}

void StateRecorder::append(const RecordRow& row) {
  if (!file_) throw std::logic_error(path_ + ": append() after close()");
  if (row.flags.find_first_of(",\"\r\n") != std::string::npos)
    throw std::invalid_argument("StateRecorder: flags must not contain ',', '\"' or newlines: " + row.flags);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.6f,%llu,%d,", row.t_s, static_cast<unsigned long long>(row.cycle),
                row.n_sources);
  std::string line = buf + row.flags;
  append_state(line, row.X_WG);
  if (with_tip_) append_state(line, row.X_WP);
  append_state(line, row.true_X_WG);
  if (with_tip_) append_state(line, row.true_X_WP);
  line += '\n';
  if (failed_) throw InputError(path_ + ": an earlier write failed; nothing more is recorded");
  // One fwrite of the whole line, then flush: a kill can only cut the line being written.
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
    const int err = errno;
    // A full disk may have taken part of the line: cut the file back to the last whole row, so that
    // what was recorded stays readable, and record nothing more.
    failed_ = true;
    const bool cut = ::ftruncate(fileno(file_), committed_bytes_) == 0;
    throw InputError(path_ + ": write failed: " + std::strerror(err) +
                     (cut ? "; the file keeps the " + std::to_string(rows_written_) + " rows written before"
                          : "; the last line may be cut"));
  }
  committed_bytes_ += static_cast<long>(line.size());
  ++rows_written_;
}

void StateRecorder::close() {
  if (!file_) return;
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw InputError(path_ + ": close failed: " + std::strerror(errno));
}

// ---- reading ----
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string f = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = f.find_first_not_of(" \t");
    const auto e = f.find_last_not_of(" \t\r");
    fields.push_back(b == std::string::npos ? "" : f.substr(b, e - b + 1));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

class RowParser {
 public:
  RowParser(const std::string& path, std::size_t line_no, const std::vector<std::string>& header,
            const std::vector<std::string>& fields)
      : path_(path), line_no_(line_no), header_(header), fields_(fields) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_ + ":" + std::to_string(line_no_) + ": " + what);
  }
  const std::string& text(int col) const { return fields_[static_cast<std::size_t>(col)]; }

  /// The column's number, finite and in `range`.
  double number(int col, const NumberRange& range = NumberRange::finite()) const {
    return parse_number(text(col), range, path_ + ":" + std::to_string(line_no_) + ": column '" + header_[col] + "'");
  }
  long long integer(int col) const {
    const std::string& s = text(col);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE)
      fail("column '" + header_[col] + "': not an integer: '" + s + "'");
    return v;
  }
  /// A group of six columns: all empty -> absent, all numbers -> value, otherwise an error.
  std::optional<StateVector> state(const std::array<int, 6>& cols) const {
    int empty = 0;
    for (int c : cols) empty += text(c).empty() ? 1 : 0;
    if (empty == 6) return std::nullopt;
    if (empty != 0)
      for (int c : cols)
        if (text(c).empty()) fail("column '" + header_[c] + "': empty while other values of the state are set");
    std::array<double, 6> v{};
    for (std::size_t i = 0; i < 6; ++i)
      v[i] = number(cols[i], i < 3 ? NumberRange::closed(-kMaxCoordinate_mm, kMaxCoordinate_mm)
                                   : NumberRange::closed(-kMaxAngle_deg, kMaxAngle_deg));
    return StateVector{v[0], v[1], v[2], v[3], v[4], v[5]};
  }

 private:
  const std::string& path_;
  std::size_t line_no_;
  const std::vector<std::string>& header_;
  const std::vector<std::string>& fields_;
};

}  // namespace

std::vector<RecordRow> read_records(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open for reading: " + std::strerror(errno));
  std::vector<std::string> header;
  std::map<std::string, int> index;
  std::size_t header_line = 0;
  auto column = [&](const std::string& name) {
    const auto it = index.find(name);
    return it == index.end() ? -1 : it->second;
  };
  // Column indices of a state group; -1 entries mean absent. Partly present groups are an error.
  auto group = [&](const std::string& prefix, const std::string& suffix, bool required) {
    std::array<int, 6> cols{};
    const auto names = group_columns(prefix, suffix);
    int found = 0;
    for (std::size_t i = 0; i < 6; ++i) found += (cols[i] = column(names[i])) >= 0 ? 1 : 0;
    if (found == 0 && !required) return std::optional<std::array<int, 6>>{};
    for (std::size_t i = 0; i < 6; ++i)
      if (cols[i] < 0)
        throw InputError(path + ":" + std::to_string(header_line) + ": missing required column '" + names[i] + "'");
    return std::optional<std::array<int, 6>>{cols};
  };

  std::vector<RecordRow> rows;
  std::optional<std::array<int, 6>> g_meas, p_meas, g_true, p_true;
  int c_t = -1, c_cycle = -1, c_n = -1, c_flags = -1;
  std::string line;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto fields = split_csv(line);
    if (header.empty()) {
      header = fields;
      header_line = line_no;
      for (std::size_t i = 0; i < header.size(); ++i) index.emplace(header[i], static_cast<int>(i));
      if ((c_t = column("t_s")) < 0)
        throw InputError(path + ":" + std::to_string(line_no) + ": missing required column 't_s'");
      c_cycle = column("cycle");
      c_n = column("n_sources");
      c_flags = column("flags");
      // A replay's record names its groups tool_ and path_ (ColumnPrefixes).
      const bool replay = column("tool_x_mm") >= 0 && column("x_mm") < 0;
      const ColumnPrefixes px = replay ? ColumnPrefixes{"tool_", "path_"} : ColumnPrefixes{};
      g_meas = group(px.measured, "", true);
      p_meas = group(px.measured, "p", false);
      g_true = group(px.reference, "", false);
      p_true = group(px.reference, "p", false);
      continue;
    }
    const RowParser p(path, line_no, header, fields);
    if (fields.size() != header.size())
      p.fail("expected " + std::to_string(header.size()) + " fields, found " + std::to_string(fields.size()));
    RecordRow r;
    // A recording's time runs from 0 for minutes; up to 1e7 s (115 days) is accepted, not a 1e308.
    r.t_s = p.number(c_t, NumberRange::closed(0, 1e7));
    r.cycle = rows.size();
    if (c_cycle >= 0) {
      const long long c = p.integer(c_cycle);
      if (c < 0) p.fail("column 'cycle': negative value '" + p.text(c_cycle) + "'");
      r.cycle = static_cast<std::uint64_t>(c);
    }
    r.n_sources = c_n >= 0 ? static_cast<int>(p.integer(c_n)) : -1;
    if (c_flags >= 0) r.flags = p.text(c_flags);
    r.X_WG = p.state(*g_meas);
    if (p_meas) r.X_WP = p.state(*p_meas);
    if (g_true) r.true_X_WG = p.state(*g_true);
    if (p_true) r.true_X_WP = p.state(*p_true);
    rows.push_back(std::move(r));
  }
  if (header.empty()) throw InputError(path + ": no header row (expected at least t_s,x_mm,...,roll_deg)");
  return rows;
}

}  // namespace humanpt::report
