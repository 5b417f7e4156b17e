#include <humanpt/path/path_io.hpp>

#include <humanpt/atomic_file.hpp>

#include <humanpt/report/csv_sidecar.hpp>
#include <humanpt/report/plot.hpp>
#include <humanpt/report/recorder.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>

namespace humanpt::path {
namespace {

// File line of each data row, for messages: read_records keeps no line numbers.
std::vector<int> data_lines(const std::string& file) {
  std::ifstream in(file);
  std::vector<int> lines;
  bool header = false;
  int no = 0;
  for (std::string l; std::getline(in, l);) {
    ++no;
    if (l.empty() || l[0] == '#' || l.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (!header) { header = true; continue; }
    lines.push_back(no);
  }
  return lines;
}

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

LoadedPath load_path(const std::string& file, PathSource source, int min_points) {
  const std::vector<report::RecordRow> rows = report::read_records(file);
  const bool any_tip = std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.X_WP.has_value(); });
  if (source == PathSource::kTip && !any_tip) throw InputError(file + ": no tip (xp_mm..rollp_deg) values");
  LoadedPath out;
  out.tip = source == PathSource::kTip || (source == PathSource::kAuto && any_tip);
  const std::vector<int> lines = data_lines(file);
  static const std::array<const char*, 6> kG{"x_mm", "y_mm", "z_mm", "yaw_deg", "pitch_deg", "roll_deg"};
  static const std::array<const char*, 6> kP{"xp_mm", "yp_mm", "zp_mm", "yawp_deg", "pitchp_deg", "rollp_deg"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& st = out.tip ? rows[i].X_WP : rows[i].X_WG;
    if (!st) continue;
    const std::array<double, 6> v = st->as_array();
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(v[k])) {
        const std::string where = i < lines.size() ? ":" + std::to_string(lines[i]) : "";
        throw InputError(file + where + ": column " + (out.tip ? kP : kG)[k] + " is not finite");
      }
    out.raw.p_mm.emplace_back(v[0], v[1], v[2]);
    out.raw.q.emplace_back(from_state(*st).rotation());
  }
  if (int(out.raw.p_mm.size()) < min_points)
    throw InputError(file + ": " + std::to_string(out.raw.p_mm.size()) + " usable " + (out.tip ? "tip" : "G") +
                     " states, need at least " + std::to_string(min_points));
  return out;
}

void write_path_csv(const std::string& file, const std::vector<PathSample>& path, bool tip) {
  // Only the header and the rows (pandas and numpy read it with default arguments); what the
  // columns mean, the frame and the pose's point go to the sidecar.
  std::string text = "s_mm,x_mm,y_mm,z_mm,yaw_deg,pitch_deg,roll_deg,segment\n";
  char buf[256];
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathSample& s = path[i];
    Pose pose = Pose::Identity();
    pose.linear() = s.q.normalized().toRotationMatrix();
    pose.translation() = s.p_mm;
    const StateVector st = to_state(pose);
    // The file replay reads: never a non-finite number in it (read_path_csv would refuse it anyway).
    const double v[7] = {s.s_mm, st.x_mm, st.y_mm, st.z_mm, st.yaw_deg, st.pitch_deg, st.roll_deg};
    for (double x : v)
      if (!std::isfinite(x)) throw InputError(file + ": sample " + std::to_string(i) + " is not finite; not written");
    std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d\n", v[0], v[1], v[2], v[3], v[4], v[5], v[6],
                  s.segment);
    text += buf;
  }
  const std::string point = tip ? "the driver tip P" : "the TOB frame G";
  report::CsvDescription d;
  d.what = std::string("the cleaned path of ") + point + ", resampled along its arc length";
  d.frame = "W (the cell's world frame, PSVS_MODEL.md)";
  d.columns = {{"s_mm", "arc length from the first sample, mm"},
               {"x_mm", "x of " + point + " in W, mm"},
               {"y_mm", "y of " + point + " in W, mm"},
               {"z_mm", "z of " + point + " in W, mm"},
               {"yaw_deg", "yaw of " + point + " in W, deg"},
               {"pitch_deg", "pitch of " + point + " in W, deg"},
               {"roll_deg", "roll of " + point + " in W, deg"},
               {"segment", report::describe_state_column("segment")}};
  write_csv_sidecar(file, d);
  write_file_atomic(file, text);
}

void write_segments_json(const std::string& file, const std::vector<Segment>& segments) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : segments) {
    nlohmann::json e{{"kind", to_string(s.kind)}, {"first", s.first}, {"last", s.last},
                     {"s_start_mm", s.s_start_mm}, {"s_end_mm", s.s_end_mm}, {"max_error_mm", s.max_error_mm}};
    if (s.kind == SegmentKind::kLine) {
      e["start_mm"] = vec(s.start_mm);
      e["end_mm"] = vec(s.end_mm);
    } else {
      e["centre_mm"] = vec(s.centre_mm);
      e["normal"] = vec(s.normal);
      e["u_axis"] = vec(s.u_axis);
      e["radius_mm"] = s.radius_mm;
      e["start_angle_deg"] = s.start_angle_deg;
      e["end_angle_deg"] = s.end_angle_deg;
    }
    j.push_back(e);
  }
  write_file_atomic(file, j.dump(2) + "\n");
}

std::string segment_table(const std::vector<Segment>& segments) {
  std::string t = "  #  kind  s_start_mm  s_end_mm  length_mm  max_err_mm  parameters\n";
  char buf[320];
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const Segment& s = segments[k];
    std::snprintf(buf, sizeof buf, "%3zu  %-4s  %10.2f  %8.2f  %9.2f  %10.3f  ", k, to_string(s.kind), s.s_start_mm,
                  s.s_end_mm, s.s_end_mm - s.s_start_mm, s.max_error_mm);
    t += buf;
    if (s.kind == SegmentKind::kLine)
      std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f)\n", s.start_mm.x(), s.start_mm.y(),
                    s.start_mm.z(), s.end_mm.x(), s.end_mm.y(), s.end_mm.z());
    else
      std::snprintf(buf, sizeof buf, "centre (%.2f, %.2f, %.2f) r %.2f, %.1f deg\n", s.centre_mm.x(), s.centre_mm.y(),
                    s.centre_mm.z(), s.radius_mm, s.end_angle_deg - s.start_angle_deg);
    t += buf;
  }
  return t;
}

void write_path_plot(const std::string& file, const RawPath& raw, const CleanResult& r) {
  // Axes ordered by the range of the cleaned path: the first two span the plane that shows most.
  std::array<double, 3> range{};
  for (int a = 0; a < 3; ++a) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (const auto& s : r.path) { lo = std::min(lo, s.p_mm[a]); hi = std::max(hi, s.p_mm[a]); }
    range[a] = hi - lo;
  }
  std::array<int, 3> ax{0, 1, 2};
  std::sort(ax.begin(), ax.end(), [&](int a, int b) { return range[a] > range[b]; });
  static const char* kName[] = {"x (mm)", "y (mm)", "z (mm)"};
  auto panel = [&](int h, int v, bool equal) {
    report::LinePlot plot(std::string(kName[v]).substr(0, 1) + " vs " + std::string(kName[h]).substr(0, 1),
                          kName[h], kName[v]);
    std::vector<double> rx, ry, ox, oy, cx, cy, bx, by;
    for (const auto& p : raw.p_mm) { rx.push_back(p[h]); ry.push_back(p[v]); }
    for (int i : r.outliers) { ox.push_back(raw.p_mm[i][h]); oy.push_back(raw.p_mm[i][v]); }
    for (const auto& s : r.path) { cx.push_back(s.p_mm[h]); cy.push_back(s.p_mm[v]); }
    for (const auto& s : r.segments) {
      bx.push_back(r.path[s.first].p_mm[h]);
      by.push_back(r.path[s.first].p_mm[v]);
    }
    if (!r.segments.empty()) { bx.push_back(r.path.back().p_mm[h]); by.push_back(r.path.back().p_mm[v]); }
    // Raw samples small and grey under a thick cleaned line: the line must stay visible where the raw
    // markers are dense (every cycle of a slow hand).
    plot.add({rx, ry, report::palette::kGrey, "raw", report::SeriesStyle::kMarkers, 0, 2});
    plot.add({cx, cy, report::palette::kBlue, "cleaned", report::SeriesStyle::kLine, 3});
    if (!ox.empty()) plot.add_markers(ox, oy, report::palette::kVermilion, "outliers");
    report::Series b{bx, by, report::palette::kGreen, "breakpoints", report::SeriesStyle::kMarkers, 0, 6};
    plot.add(b);
    plot.set_equal_aspect(equal);
    return plot;
  };
  report::save_panels({panel(ax[0], ax[1], true), panel(ax[0], ax[2], false)}, 1, file, 1000, 1200,
                      "recorded vs cleaned path (path.csv), " + std::to_string(r.segments.size()) +
                          " segments (path_segments.json)");
}

}  // namespace humanpt::path
