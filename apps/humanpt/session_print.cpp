#include "session_print.hpp"

#include <humanpt/log.hpp>

#include <unistd.h>

#include <cstdio>

namespace humanpt::cli {

// On a terminal the progress line is rewritten in place (\r); into a file or a pipe each call is one
// whole line (every SessionOptions::progress_every cycles), so that a log holds no carriage returns.
void print_progress(const SessionProgress& p) {
  static const bool terminal = ::isatty(STDERR_FILENO) == 1;
  if (!logging::enabled(logging::Level::Info)) return;
  char line[256];
  if (p.duration_s > 0)
    std::snprintf(line, sizeof line, "  t = %6.1f / %.1f s  tip error %.3f mm", p.t_s, p.duration_s, p.tip_error_mm);
  else
    std::snprintf(line, sizeof line, "  t = %6.1f s  cycle %6llu  samples %5llu  servo error %7.3f mm %6.3f deg  lost %llu",
                  p.t_s, static_cast<unsigned long long>(p.cycle), static_cast<unsigned long long>(p.samples),
                  p.servo_error_mm, p.servo_error_deg, static_cast<unsigned long long>(p.lost_cycles));
  if (terminal) {
    std::fprintf(stderr, "\r%s   ", line);
    std::fflush(stderr);
  } else {
    logging::info(line);
  }
}

void end_progress_line() {
  static const bool terminal = ::isatty(STDERR_FILENO) == 1;
  if (terminal && logging::enabled(logging::Level::Info)) std::fprintf(stderr, "\n");
}

void print_end(const SessionSummary& s) {
  const bool bad = is_fault(s.end) || !s.stop_error.empty();
  char text[64];
  std::snprintf(text, sizeof text, "%s", to_string(s.end));
  const std::string line = std::string("ended: ") + text + " (" + s.end_detail + "); robot " +
                           (s.robot_stopped ? "stopped" : "never started") +
                           (s.stop_error.empty() ? "" : ", stop reported: " + s.stop_error);
  if (bad) logging::error("humanpt: " + line);
  else std::printf("%s\n", line.c_str());  // how a good run ended is part of its result
  if (s.source_errors)
    logging::warn("warning: " + std::to_string(s.source_errors) + " frames could not be read, the last: " +
                  s.last_source_error);
  if (s.robot_warnings)
    logging::warn("warning: the robot warned in " + std::to_string(s.robot_warnings) + " cycles, the last: " +
                  s.last_robot_warning);
  for (const auto& e : s.write_errors) logging::error("humanpt: not written: " + e);
}

void print_files(const SessionSummary& s) {
  std::printf("files: %s  %s  %s\n", s.csv_path.c_str(), s.metrics_path.c_str(), s.summary_path.c_str());
  for (const auto& p : s.plots) std::printf("       %s\n", p.c_str());
}

}  // namespace humanpt::cli
