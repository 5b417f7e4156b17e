#include <humanpt/log.hpp>
#include <humanpt/remote/rate_limited_log.hpp>

#include <cstdio>
#include <iostream>

namespace humanpt::remote {

RateLimitedLog::RateLimitedLog(std::string prefix, std::string what, int burst, double interval_s, LogSink sink)
    : prefix_(std::move(prefix)), what_(std::move(what)), burst_(std::max(1, burst)),
      interval_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s > 0 ? interval_s : 1))),
      sink_(std::move(sink)) {}

void RateLimitedLog::emit(const std::string& line) {
  ++lines_;
  if (sink_) sink_(line);
  else logging::warn(line);
}

void RateLimitedLog::summarise(Clock::time_point now) {
  const double s = std::chrono::duration<double>(now - window_start_).count();
  char span[32];
  std::snprintf(span, sizeof span, "%.1f", s);
  emit(prefix_ + std::to_string(suppressed_) + " more " + what_ + " in the last " + span + " s (not logged one by one; last: " +
       last_suppressed_ + ")");
  suppressed_ = 0;
  window_start_ = now;
}

void RateLimitedLog::event(const std::string& line, Clock::time_point now) {
  ++events_;
  tick(now);
  // A quiet interval since the previous event ends the incident: log in full again.
  if (in_burst_ > 0 && suppressed_ == 0 && now - last_event_ >= interval_) in_burst_ = 0;
  last_event_ = now;
  if (in_burst_ < burst_) {
    ++in_burst_;
    emit(prefix_ + line);
    if (in_burst_ == burst_) window_start_ = now;
    return;
  }
  ++suppressed_;
  last_suppressed_ = line;
}

void RateLimitedLog::tick(Clock::time_point now) {
  if (suppressed_ > 0 && now - window_start_ >= interval_) summarise(now);
}

void RateLimitedLog::flush(Clock::time_point now) {
  if (suppressed_ > 0) summarise(now);
}

}  // namespace humanpt::remote
