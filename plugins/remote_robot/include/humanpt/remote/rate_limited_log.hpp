#pragma once
// A log line per event that cannot flood: the first `burst` events of an incident are logged in full,
// later ones are counted and summarised at most once per `interval_s`; a quiet interval ends the
// incident (the next event is logged in full again). Not thread-safe: one instance per thread.
// Public API of remote_robot only because robot_server.hpp includes it (its LogSink).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace humanpt::remote {

/// Where a log line goes (without its trailing newline). Empty: std::cerr.
using LogSink = std::function<void(const std::string& line)>;

class RateLimitedLog {
 public:
  using Clock = std::chrono::steady_clock;
  /// @param what plural noun for the summary ("refused clients"). @param burst lines logged in full
  /// per incident (>= 1). @param interval_s seconds between summaries (> 0).
  RateLimitedLog(std::string prefix, std::string what, int burst, double interval_s, LogSink sink = {});

  /// One event: its line is logged now (within the burst) or counted for the next summary.
  void event(const std::string& line, Clock::time_point now = Clock::now());
  /// Logs the summary when one is due (call it periodically, e.g. once per poll).
  void tick(Clock::time_point now = Clock::now());
  /// Logs the summary of what is still counted, due or not (at shutdown).
  void flush(Clock::time_point now = Clock::now());

  std::uint64_t events() const { return events_; }
  std::uint64_t lines() const { return lines_; }

 private:
  void emit(const std::string& line);
  void summarise(Clock::time_point now);

  std::string prefix_, what_;
  int burst_;
  Clock::duration interval_;
  LogSink sink_;
  int in_burst_ = 0;             // events logged in full in this incident
  std::uint64_t suppressed_ = 0; // counted since the last summary
  std::string last_suppressed_;
  Clock::time_point last_event_{}, window_start_{};
  std::uint64_t events_ = 0, lines_ = 0;
};

}  // namespace humanpt::remote
