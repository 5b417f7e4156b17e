#include "session_print.hpp"

#include <cstdio>

namespace humanpt::cli {

void print_progress(const SessionProgress& p) {
  if (p.duration_s > 0)
    std::fprintf(stderr, "\r  t = %6.1f / %.1f s  tip error %.3f mm   ", p.t_s, p.duration_s, p.tip_error_mm);
  else
    std::fprintf(stderr, "\r  t = %6.1f s  cycle %6llu  samples %5llu  servo error %7.3f mm %6.3f deg  lost %llu   ",
                 p.t_s, static_cast<unsigned long long>(p.cycle), static_cast<unsigned long long>(p.samples),
                 p.servo_error_mm, p.servo_error_deg, static_cast<unsigned long long>(p.lost_cycles));
  std::fflush(stderr);
}

void end_progress_line() { std::fprintf(stderr, "\n"); }

void print_end(const SessionSummary& s) {
  const bool bad = is_fault(s.end) || !s.stop_error.empty();
  FILE* out = bad ? stderr : stdout;
  std::fprintf(out, "%sended: %s (%s); robot %s%s%s\n", bad ? "humanpt: " : "", to_string(s.end),
               s.end_detail.c_str(), s.robot_stopped ? "stopped" : "never started",
               s.stop_error.empty() ? "" : ", stop reported: ", s.stop_error.c_str());
  if (s.source_errors)
    std::fprintf(stderr, "warning: %llu frames could not be read, the last: %s\n",
                 static_cast<unsigned long long>(s.source_errors), s.last_source_error.c_str());
  if (s.robot_warnings)
    std::fprintf(stderr, "warning: the robot warned in %llu cycles, the last: %s\n",
                 static_cast<unsigned long long>(s.robot_warnings), s.last_robot_warning.c_str());
  for (const auto& e : s.write_errors) std::fprintf(stderr, "humanpt: not written: %s\n", e.c_str());
}

void print_files(const SessionSummary& s) {
  std::printf("files: %s  %s  %s\n", s.csv_path.c_str(), s.metrics_path.c_str(), s.summary_path.c_str());
  for (const auto& p : s.plots) std::printf("       %s\n", p.c_str());
}

}  // namespace humanpt::cli
