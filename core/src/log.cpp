#include <humanpt/log.hpp>

#include <humanpt/errors.hpp>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdarg>
#include <cstdio>
#include <memory>

namespace humanpt::logging {
namespace {

spdlog::logger& logger() {
  static const std::shared_ptr<spdlog::logger> instance = [] {
    auto console = std::make_shared<spdlog::sinks::stderr_sink_mt>();
    console->set_pattern("%v");  // the terminal keeps the program's messages as they were
    auto l = std::make_shared<spdlog::logger>("humanpt", console);
    l->set_level(spdlog::level::info);
    l->flush_on(spdlog::level::trace);  // a crash loses no diagnostic
    return l;
  }();
  return *instance;
}

spdlog::level::level_enum to_spdlog(Level l) {
  switch (l) {
    case Level::Trace: return spdlog::level::trace;
    case Level::Debug: return spdlog::level::debug;
    case Level::Info: return spdlog::level::info;
    case Level::Warn: return spdlog::level::warn;
    case Level::Error: return spdlog::level::err;
    case Level::Off: return spdlog::level::off;
  }
  return spdlog::level::info;
}

}  // namespace

void write(Level level, const std::string& message) noexcept {
  try {
    logger().log(to_spdlog(level), "{}", message);
  } catch (...) {
    // A diagnostic that cannot be written must not end the program (or the robot's loop).
  }
}

void writef(Level level, const char* format, ...) noexcept {
  if (!enabled(level)) return;
  char small[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(small, sizeof small, format, args);
  va_end(args);
  if (n < 0) return;
  if (static_cast<size_t>(n) < sizeof small) return write(level, small);
  std::string big(static_cast<size_t>(n) + 1, '\0');  // a long message: format again into its own size
  va_start(args, format);
  std::vsnprintf(big.data(), big.size(), format, args);
  va_end(args);
  big.resize(static_cast<size_t>(n));
  write(level, big);
}

bool enabled(Level level) noexcept { return logger().should_log(to_spdlog(level)); }

const char* level_names() { return "trace, debug, info, warn, error or off"; }

void set_level(const std::string& level) {
  const spdlog::level::level_enum l = spdlog::level::from_str(level);
  // from_str gives off for any unknown name: only "off" itself may mean off.
  if (l == spdlog::level::off && level != "off")
    throw InputError(std::string("--log-level: expected ") + level_names() + ", got '" + level + "'");
  logger().set_level(l);
}

void add_file(const std::string& file) {
  try {
    auto sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(file, /*truncate=*/false);
    sink->set_formatter(
        std::make_unique<spdlog::pattern_formatter>("%Y-%m-%dT%H:%M:%S.%eZ %l %v", spdlog::pattern_time_type::utc));
    logger().sinks().push_back(sink);
  } catch (const spdlog::spdlog_ex& e) {
    throw InputError("--log-file " + file + ": cannot open: " + e.what());
  }
}

}  // namespace humanpt::logging
