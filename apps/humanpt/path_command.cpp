// humanpt path: recorded states -> cleaned path, lines/arcs segments, plot, VAL II and URScript.
#include "commands.hpp"
#include "number_option.hpp"

#include <humanpt/atomic_file.hpp>
#include <humanpt/log.hpp>
#include <humanpt/path/path_io.hpp>
#include <humanpt/path/programs.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace humanpt::cli {
namespace {

struct PathOptions {
  std::string in, out_dir, segments, plot, val2, urscript, source = "auto";
  std::vector<double> ur_base, tcp;  // 6 numbers each when given
  path::CleanOptions clean;
  path::ProgramOptions program;

  // --out is a folder (the CLI convention, docs/cli.md); default: the folder of the input.
  std::string folder() const {
    if (!out_dir.empty()) return out_dir;
    const auto parent = std::filesystem::path(in).parent_path();
    return parent.empty() ? "." : parent.string();
  }
  std::string csv() const { return (std::filesystem::path(folder()) / "path.csv").string(); }
  std::string segments_file() const {
    return !segments.empty() ? segments : (std::filesystem::path(folder()) / "path_segments.json").string();
  }
  std::string plot_file() const { return !plot.empty() ? plot : (std::filesystem::path(folder()) / "path.png").string(); }
};

StateVector six(const std::vector<double>& v) { return StateVector{v[0], v[1], v[2], v[3], v[4], v[5]}; }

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
    path::ProgramOptions program = o.program;
    if (!o.ur_base.empty()) program.ur_base = six(o.ur_base);
    if (!o.tcp.empty()) program.tcp = six(o.tcp);
    try {
      if (!o.val2.empty()) val2 = path::write_val2(r.path, r.segments, program);
      if (!o.urscript.empty()) urscript = path::write_urscript(r.path, r.segments, program);
    } catch (const std::invalid_argument& e) {
      throw InputError(o.in + ": " + e.what());
    }
    // Output folders are created, as `humanpt run --out` does.
    for (const std::string& f : {o.csv(), o.plot_file(), o.val2, o.urscript, o.segments_file()})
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
      path::write_path_csv(o.csv(), r.path, loaded.tip);
      wrote.push_back(o.csv());
      path::write_segments_json(o.segments_file(), r.segments);
      wrote.push_back(o.segments_file());
      path::write_path_plot(o.plot_file(), loaded.raw, r);
      wrote.push_back(o.plot_file());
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
    logging::error(std::string("humanpt path: ") + e.what());
    return 1;
  }
}

}  // namespace

void add_path_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PathOptions>();
  CLI::App* cmd = app.add_subcommand("path", "Clean a recorded path, segment it into lines/arcs, export robot programs");
  cmd->add_option("states,--in", o->in, "recorded states CSV (humanpt run's states.csv)")->required();
  cmd->add_option("--out", o->out_dir, "output folder: path.csv, path_segments.json, path.png (default: the input's folder)")
      ->check([](const std::string& d) {
        const auto ext = std::filesystem::path(d).extension();
        return ext == ".csv" ? std::string("--out is the output folder (it gets path.csv), got the file name '" + d + "'")
                             : std::string();
      });
  cmd->add_option("--segments", o->segments, "segments JSON file (default: <out>/path_segments.json)");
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
  cmd->add_option("--plot", o->plot, "PNG file of raw vs cleaned path with breakpoints (default: <out>/path.png)");
  cmd->add_option("--val2", o->val2, "VAL II program file (.PG text; locations in W)");
  cmd->add_option("--urscript", o->urscript, "URScript program file (poses in the UR base frame, see --ur-base)");
  cmd->add_option("--program-name", o->program.name, "name of the exported program")->capture_default_str();
  cmd->add_option("--speed-mm-s", o->program.speed_mm_s, "speed in the exported programs")
      ->check(NumberIn(path::ProgramLimits::speed_mm_s()))
      ->capture_default_str();
  cmd->add_option("--accel-mm-s2", o->program.accel_mm_s2, "URScript: acceleration of every move (a=)")
      ->check(NumberIn(path::ProgramLimits::accel_mm_s2()))
      ->capture_default_str();
  cmd->add_option("--ur-base", o->ur_base,
                  "URScript: ^B T_W, the cell frame W in the UR base frame B: x,y,z (mm),yaw,pitch,roll (deg) "
                  "(default: B is W)")
      ->expected(6)
      ->delimiter(',')
      ->check(NumberIn(NumberRange::closed(-10000, 10000)));
  cmd->add_option("--tcp", o->tcp,
                  "URScript: ^F T_T, the tool centre point in the UR flange frame: x,y,z (mm),yaw,pitch,roll (deg) "
                  "-> set_tcp (default: none, the controller's TCP)")
      ->expected(6)
      ->delimiter(',')
      ->check(NumberIn(NumberRange::closed(-1000, 1000)));
  cmd->callback([o, &exit_code] { exit_code = run_path(*o); });
}

}  // namespace humanpt::cli
