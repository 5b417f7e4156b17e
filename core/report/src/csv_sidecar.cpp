#include <humanpt/report/csv_sidecar.hpp>

#include <humanpt/atomic_file.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>

namespace humanpt::report {

std::string sidecar_path(const std::string& csv_path) { return csv_path + "-metadata.json"; }

void write_csv_sidecar(const std::string& csv_path, const CsvDescription& d) {
  nlohmann::json cols = nlohmann::json::array();
  for (const auto& [name, what] : d.columns) cols.push_back({{"name", name}, {"dc:description", what}});
  nlohmann::json j{{"@context", "http://www.w3.org/ns/csvw"},
                   {"url", std::filesystem::path(csv_path).filename().string()},
                   {"description", d.what},
                   {"angles", kAngleConvention},
                   {"tableSchema", {{"columns", cols}}}};
  if (!d.frame.empty()) j["frame"] = d.frame;
  if (!d.metadata.empty()) j["metadata"] = d.metadata;
  write_file_atomic(sidecar_path(csv_path), j.dump(2) + "\n");
}

std::string describe_state_column(const std::string& name) {
  static const std::map<std::string, std::string> fixed = {
      {"t_s", "time since the start of the run, s"},
      {"cycle", "servo cycle index"},
      {"n_sources", "light sources found this cycle (0-3; -1 unknown)"},
      {"flags", "'|'-joined cycle flags (ok, partial, lost, returning, robot flags)"},
      {"s_mm", "arc length along the path, mm"},
      {"segment", "index of the line/arc segment (the _segments.json entry)"},
  };
  if (const auto it = fixed.find(name); it != fixed.end()) return it->second;
  // <prefix><stem>[p]_<unit>: prefix says whose value, the trailing p says the tip P instead of G.
  const auto us = name.rfind('_');
  if (us == std::string::npos) return "";
  std::string head = name.substr(0, us);
  const std::string unit = name.substr(us + 1);
  std::string whose = "measured";
  for (const auto& [prefix, who] : std::map<std::string, std::string>{
           {"true_", "ground truth (simulator) of"}, {"path_", "the path's target for"}, {"tool_", "measured (robot kinematics)"}})
    if (head.rfind(prefix, 0) == 0) {
      head = head.substr(prefix.size());
      whose = who;
    }
  static const char* stems[] = {"x", "y", "z", "yaw", "pitch", "roll"};
  for (const char* s : stems) {
    const std::string st(s);
    std::string body;
    if (head == st) body = "the TOB frame G";
    else if (head == st + "p") body = "the driver tip P";
    else continue;
    if (whose.rfind("the path", 0) == 0 || whose.rfind("measured (robot", 0) == 0) body = "the tool tip T";
    const bool angle = st == "yaw" || st == "pitch" || st == "roll";
    return whose + " " + st + (angle ? " angle" : " position") + " of " + body + " in W, " + unit;
  }
  return "";
}

}  // namespace humanpt::report
