#include <humanpt/calibration/path_file.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <array>
#include <fstream>
#include <sstream>

namespace humanpt::calibration {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) {
    const auto a = f.find_first_not_of(" \t\r"), b = f.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : f.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
int find(const std::vector<std::string>& h, const std::string& name) {
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h[i] == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

std::vector<PathSample> read_path_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the path file");
  std::string line;
  std::size_t n = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw InputError(path + ": no header line");
  int key = find(header, "t_s");
  if (key < 0) key = find(header, "s_mm");
  if (key < 0) throw InputError(path + ":" + std::to_string(n) + ": missing column t_s or s_mm");
  // A recorded run has both G (x_mm) and tip (xp_mm) columns: the tip is what the torch follows.
  const std::array<const char*, 6> stems{"x", "y", "z", "yaw", "pitch", "roll"};
  const bool tip = find(header, "xp_mm") >= 0;
  std::array<int, 6> col{};
  for (std::size_t i = 0; i < 6; ++i) {
    const std::string name = std::string(stems[i]) + (tip ? "p" : "") + (i < 3 ? "_mm" : "_deg");
    col[i] = find(header, name);
    if (col[i] < 0) throw InputError(path + ":" + std::to_string(n) + ": missing column " + name);
  }
  std::vector<PathSample> out;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split(line);
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (f.size() != header.size())
      throw InputError(where + "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    bool all_empty = true;
    for (int c : col) all_empty = all_empty && f[static_cast<std::size_t>(c)].empty();
    if (all_empty) continue;  // TOB lost in this sample: nothing to follow
    // Every value finite and in range here, at its line: not left to the reachability check of replay.
    auto num = [&](int c, const NumberRange& range) {
      return parse_number(f[static_cast<std::size_t>(c)], range,
                          where + "column '" + header[static_cast<std::size_t>(c)] + "'");
    };
    const NumberRange pos = NumberRange::closed(-kMaxCoordinate_mm, kMaxCoordinate_mm);
    const NumberRange ang = NumberRange::closed(-kMaxAngle_deg, kMaxAngle_deg);
    PathSample p;
    p.key = num(key, NumberRange::finite());
    p.X_WP = {num(col[0], pos), num(col[1], pos), num(col[2], pos), num(col[3], ang), num(col[4], ang), num(col[5], ang)};
    out.push_back(p);
  }
  if (out.size() < 2) throw InputError(path + ": a path needs at least 2 samples, got " + std::to_string(out.size()));
  return out;
}

}  // namespace humanpt::calibration
