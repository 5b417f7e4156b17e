// humanpt path: recorded states -> cleaned path, lines/arcs segments, plot, VAL II and URScript.
#include <filesystem>
#include "commands.hpp"

#include <humanpt/path/path_io.hpp>
#include <humanpt/path/programs.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace humanpt::cli {
namespace {

struct PathOptions {
  std::string in, out, segments, plot, val2, urscript, source = "auto";
  path::CleanOptions clean;
  path::ProgramOptions program;
};

void write_text(const std::string& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw InputError(file + ": cannot write");
}

// Default segments file: <out without .csv>_segments.json.
std::string segments_file(const PathOptions& o) {
  if (!o.segments.empty()) return o.segments;
  std::string stem = o.out;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0) stem.resize(stem.size() - 4);
  return stem + "_segments.json";
}

int run_path(const PathOptions& o) {
  try {
    const path::PathSource src = o.source == "tip" ? path::PathSource::kTip
                                 : o.source == "g" ? path::PathSource::kG
                                                   : path::PathSource::kAuto;
    const path::LoadedPath loaded = path::load_path(o.in, src);
    path::CleanResult r;
    try {
      r = path::clean_path(loaded.raw, o.clean);
    } catch (const std::invalid_argument& e) {
      throw InputError(o.in + ": " + e.what());
    }
    // Output folders are created, as `humanpt run --out` does.
    for (const std::string& f : {o.out, o.plot, o.val2, o.urscript})
      if (!f.empty() && std::filesystem::path(f).has_parent_path())
        std::filesystem::create_directories(std::filesystem::path(f).parent_path());
    path::write_path_csv(o.out, r.path, loaded.tip);
    path::write_segments_json(segments_file(o), r.segments);
    std::printf("%s: %zu %s states, %zu outliers removed, %zu corners -> %zu samples at <= %.3g mm, %zu segments\n",
                o.in.c_str(), loaded.raw.p_mm.size(), loaded.tip ? "tip" : "G", r.outliers.size(),
                r.corners_mm.size(), r.path.size(), o.clean.spacing_mm, r.segments.size());
    std::printf("%s", path::segment_table(r.segments).c_str());
    std::printf("wrote %s, %s", o.out.c_str(), segments_file(o).c_str());
    if (!o.plot.empty()) { path::write_path_plot(o.plot, loaded.raw, r); std::printf(", %s", o.plot.c_str()); }
    if (!o.val2.empty()) { write_text(o.val2, path::write_val2(r.path, r.segments, o.program)); std::printf(", %s", o.val2.c_str()); }
    if (!o.urscript.empty()) {
      write_text(o.urscript, path::write_urscript(r.path, r.segments, o.program));
      std::printf(", %s", o.urscript.c_str());
    }
    std::printf("\n");
    return 0;
  } catch (const InputError& e) {
    std::cerr << "humanpt path: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void add_path_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PathOptions>();
  CLI::App* cmd = app.add_subcommand("path", "Clean a recorded path, segment it into lines/arcs, export robot programs");
  cmd->add_option("--in", o->in, "recorded states CSV (humanpt run's states.csv)")->required();
  cmd->add_option("--out", o->out, "cleaned path CSV")->required();
  cmd->add_option("--segments", o->segments, "segments JSON (default: <out>_segments.json)");
  cmd->add_option("--source", o->source, "auto (tip if recorded, else G), tip or g")
      ->check(CLI::IsMember({"auto", "tip", "g"}));
  cmd->add_option("--spacing-mm", o->clean.spacing_mm, "resampling step along the arc length")->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance-mm", o->clean.tolerance_mm, "max fit error of a line or arc")->check(CLI::PositiveNumber);
  cmd->add_option("--outlier-mm", o->clean.outlier_mm, "outlier threshold against the local fits")->check(CLI::PositiveNumber);
  cmd->add_option("--corner-deg", o->clean.corner_angle_deg, "turning angle that makes a corner");
  cmd->add_option("--smooth-mm", o->clean.smooth_half_width_mm, "half-width of the smoothing window");
  cmd->add_option("--plot", o->plot, "PNG of raw vs cleaned path with breakpoints");
  cmd->add_option("--val2", o->val2, "VAL II program (.PG text)");
  cmd->add_option("--urscript", o->urscript, "URScript program");
  cmd->add_option("--program-name", o->program.name, "name of the exported program");
  cmd->add_option("--speed-mm-s", o->program.speed_mm_s, "speed in the exported programs")->check(CLI::PositiveNumber);
  cmd->callback([o, &exit_code] { exit_code = run_path(*o); });
}

}  // namespace humanpt::cli
