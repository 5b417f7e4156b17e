#include <humanpt/report/report.hpp>

#include <humanpt/atomic_file.hpp>

#include <humanpt/errors.hpp>
#include <humanpt/report/paper_tables.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>

namespace humanpt::report {
namespace {

constexpr int kColWidth = 13;

struct RowDef {
  const char* name;
  const AxisValues ErrorTable::*ours;
  const AxisValues PaperTable::*paper;  // nullptr: see `paper_sd`
  bool ratio;
};
// SD is optional in PaperTable, so it is handled apart from the three rows every table has.
const RowDef kRows[] = {{"ME", &ErrorTable::me, &PaperTable::me, false},
                        {"MAE", &ErrorTable::mae, &PaperTable::mae, true},
                        {"MaxE", &ErrorTable::max_e, &PaperTable::max_e, true},
                        {"SD", &ErrorTable::sd, nullptr, false}};

const AxisValues* paper_row(const PaperTable& p, const RowDef& row) {
  if (row.paper) return &(p.*row.paper);
  return p.sd ? &*p.sd : nullptr;
}

// Fixed point for readable numbers; tiny non-zero values (the paper's ~1e-13 ME) in exponent form.
std::string format_value(double v) {
  char buf[32];
  const bool tiny = v != 0 && std::abs(v) < 1e-3;
  std::snprintf(buf, sizeof buf, tiny ? "%.2e" : "%.4f", v);
  return buf;
}

std::string format_ratio(double r) {
  if (std::isnan(r)) return "n/a";
  if (std::isinf(r)) return "exact";
  const bool better = r >= 1;
  const double k = better ? r : 1 / r;
  char buf[32];
  if (k >= 1000) std::snprintf(buf, sizeof buf, ">999x %s", better ? "better" : "worse");
  else std::snprintf(buf, sizeof buf, k < 10 ? "%.1fx %s" : "%.0fx %s", k, better ? "better" : "worse");
  return buf;
}

std::string cells(const char* row, const char* kind, const std::function<std::string(std::size_t)>& cell) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%-5s %-6s", row, kind);
  std::string line = buf;
  for (std::size_t i = 0; i < 6; ++i) {
    std::snprintf(buf, sizeof buf, "%*s", kColWidth, cell(i).c_str());
    line += buf;
  }
  return line + "\n";
}

nlohmann::json axis_object(const AxisValues& v) {
  nlohmann::json o = nlohmann::json::object();
  for (std::size_t i = 0; i < 6; ++i) o[kAxisNames[i]] = v[i];
  return o;
}

}  // namespace

double improvement_ratio(double paper, double ours) {
  if (ours == 0) return paper == 0 ? std::nan("") : INFINITY;
  return paper / ours;
}

std::string format_error_table(const std::string& experiment, const ErrorTable& ours,
                               const std::optional<DistanceSummary>& path_deviation, const std::string& reference) {
  const PaperTable* paper = find_paper_table(experiment);
  std::string out = experiment + ": errors of " + ours.state + " (measured - " + reference + "), " +
                    std::to_string(ours.samples) +
                    " samples; mm and deg; SD with n-1";
  if (paper) out += "; paper: Table " + std::to_string(paper->number);
  out += "\n" + cells("", "", [](std::size_t i) { return std::string(kAxisNames[i]); });
  for (const RowDef& row : kRows) {
    const AxisValues& o = ours.*row.ours;
    out += cells(row.name, "ours", [&](std::size_t i) { return format_value(o[i]); });
    if (!paper) continue;
    const AxisValues* p = paper_row(*paper, row);
    out += cells("", "paper", [&](std::size_t i) { return p ? format_value((*p)[i]) : std::string("-"); });
    if (row.ratio && p)
      out += cells("", "ratio", [&](std::size_t i) { return format_ratio(improvement_ratio((*p)[i], o[i])); });
  }
  if (path_deviation) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "path deviation: mean %.4f mm, max %.4f mm, rms %.4f mm (%zu samples)\n",
                  path_deviation->mean_mm, path_deviation->max_mm, path_deviation->rms_mm,
                  path_deviation->count);
    out += buf;
  }
  return out;
}

void write_metrics_json(const std::string& path, const std::string& experiment, const ErrorTable& ours,
                        const std::optional<DistanceSummary>& path_deviation, const MetricsExtra& extra,
                        const MetricsText& text) {
  using nlohmann::json;
  json j;
  j["experiment"] = experiment;
  j["state"] = ours.state;
  j["samples"] = ours.samples;
  j["units"] = {{"position", "mm"}, {"angle", "deg"}};
  j["sd"] = "sample (n-1)";
  for (const RowDef& row : kRows) j["table"][row.name] = axis_object(ours.*row.ours);
  if (const PaperTable* paper = find_paper_table(experiment)) {
    j["paper"]["table_number"] = paper->number;
    for (const RowDef& row : kRows) {
      const AxisValues* p = paper_row(*paper, row);
      if (!p) continue;
      j["paper"][row.name] = axis_object(*p);
      if (!row.ratio) continue;
      for (std::size_t i = 0; i < 6; ++i) {
        const double r = improvement_ratio((*p)[i], (ours.*row.ours)[i]);
        j["improvement"][row.name][kAxisNames[i]] = std::isfinite(r) ? json(r) : json(nullptr);
      }
    }
  }
  if (path_deviation)
    j["path_deviation"] = {{"mean_mm", path_deviation->mean_mm}, {"max_mm", path_deviation->max_mm},
                           {"rms_mm", path_deviation->rms_mm}, {"count", path_deviation->count}};
  j["extra"] = json::object();
  for (const auto& [key, v] : extra) {
    const bool integral = std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e15;
    j["extra"][key] = integral ? json(static_cast<long long>(v)) : json(v);
  }
  for (const auto& [key, v] : text) j["run"][key] = v;
  write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace humanpt::report
