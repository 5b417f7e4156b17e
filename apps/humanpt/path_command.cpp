// humanpt path: recorded states -> cleaned path, lines/arcs segments, plot, VAL II and URScript.
#include "commands.hpp"
#include "number_option.hpp"

#include <humanpt/atomic_file.hpp>
#include <humanpt/path/path_io.hpp>
#include <humanpt/path/programs.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace humanpt::cli {
namespace {

struct PathOptions {
  std::string in, out, segments, plot, val2, urscript, source = "auto";
  path::CleanOptions clean;
  path::ProgramOptions program;
};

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
    // Every output is made first (the programs' last guard may refuse a value), then each is written
    // atomically; "wrote" lists only the files that were written.
    std::string val2, urscript;
    try {
      if (!o.val2.empty()) val2 = path::write_val2(r.path, r.segments, o.program);
      if (!o.urscript.empty()) urscript = path::write_urscript(r.path, r.segments, o.program);
    } catch (const std::invalid_argument& e) {
      throw InputError(o.in + ": " + e.what());
    }
    // Output folders are created, as `humanpt run --out` does.
    for (const std::string& f : {o.out, o.plot, o.val2, o.urscript, segments_file(o)})
      if (!f.empty() && std::filesystem::path(f).has_parent_path()) {
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(f).parent_path(), ec);
        if (ec) throw InputError(f + ": cannot create its folder: " + ec.message());
      }
    std::printf("%s: %zu %s states, %zu outliers removed, %zu corners -> %zu samples at <= %.3g mm, %zu segments\n",
                o.in.c_str(), loaded.raw.p_mm.size(), loaded.tip ? "tip" : "G", r.outliers.size(),
                r.corners_mm.size(), r.path.size(), o.clean.spacing_mm, r.segments.size());
    std::printf("%s", path::segment_table(r.segments).c_str());
    std::vector<std::string> wrote;
    auto report_written = [&] {
      if (wrote.empty()) return;
      std::string line = "wrote ";
      for (std::size_t i = 0; i < wrote.size(); ++i) line += (i ? ", " : "") + wrote[i];
      std::printf("%s\n", line.c_str());
    };
    try {
      path::write_path_csv(o.out, r.path, loaded.tip);
      wrote.push_back(o.out);
      path::write_segments_json(segments_file(o), r.segments);
      wrote.push_back(segments_file(o));
      if (!o.plot.empty()) { path::write_path_plot(o.plot, loaded.raw, r); wrote.push_back(o.plot); }
      if (!o.val2.empty()) { write_file_atomic(o.val2, val2); wrote.push_back(o.val2); }
      if (!o.urscript.empty()) { write_file_atomic(o.urscript, urscript); wrote.push_back(o.urscript); }
    } catch (const InputError&) {
      report_written();  // what was complete before the failure is there and says so
      std::fflush(stdout);
      throw;
    }
    report_written();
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
  cmd->add_option("--spacing-mm", o->clean.spacing_mm, "resampling step along the arc length")
      ->check(NumberIn(path::CleanLimits::spacing_mm()));
  cmd->add_option("--tolerance-mm", o->clean.tolerance_mm, "max fit error of a line or arc")
      ->check(NumberIn(path::CleanLimits::tolerance_mm()));
  cmd->add_option("--outlier-mm", o->clean.outlier_mm, "outlier threshold against the local fits")
      ->check(NumberIn(path::CleanLimits::outlier_mm()));
  cmd->add_option("--corner-deg", o->clean.corner_angle_deg, "turning angle that makes a corner")
      ->check(NumberIn(path::CleanLimits::corner_angle_deg()));
  cmd->add_option("--smooth-mm", o->clean.smooth_half_width_mm, "half-width of the smoothing window")
      ->check(NumberIn(path::CleanLimits::smooth_half_width_mm()));
  cmd->add_option("--plot", o->plot, "PNG of raw vs cleaned path with breakpoints");
  cmd->add_option("--val2", o->val2, "VAL II program (.PG text)");
  cmd->add_option("--urscript", o->urscript, "URScript program");
  cmd->add_option("--program-name", o->program.name, "name of the exported program");
  cmd->add_option("--speed-mm-s", o->program.speed_mm_s, "speed in the exported programs")
      ->check(NumberIn(path::ProgramLimits::speed_mm_s()));
  cmd->callback([o, &exit_code] { exit_code = run_path(*o); });
}

}  // namespace humanpt::cli
