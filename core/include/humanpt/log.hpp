#pragma once
// The one logger of the host, the core and every plugin (spdlog, Debian libspdlog-dev, behind this
// header). Diagnostics - progress notes, warnings, errors - go through it to stderr (and to --log-file
// with timestamps); command results (tables, JSON lines, "wrote ...") stay on stdout and do not use it.
// The logger lives in libhumanpt_core.so, which every plugin links: a plugin's messages obey the
// host's --log-level, and no plugin needs another plugin (or spdlog's headers) for it.
#include <string>

namespace humanpt::logging {

enum class Level { Trace, Debug, Info, Warn, Error, Off };

/// Writes one message (no trailing newline needed) if `level` is enabled. Never throws.
void write(Level level, const std::string& message) noexcept;
inline void debug(const std::string& m) noexcept { write(Level::Debug, m); }
inline void info(const std::string& m) noexcept { write(Level::Info, m); }
inline void warn(const std::string& m) noexcept { write(Level::Warn, m); }
inline void error(const std::string& m) noexcept { write(Level::Error, m); }
/// printf-style, for messages built from C strings and numbers: writef(Level::Warn, "%s: %d", a, n). Never throws.
void writef(Level level, const char* format, ...) noexcept __attribute__((format(printf, 2, 3)));
/// True if a message at `level` would be written (to skip building an expensive one).
bool enabled(Level level) noexcept;

/// Level names accepted by configure: trace, debug, info, warn, error, off.
const char* level_names();

/// Sets the level (default info). @throws InputError "--log-level: expected trace, debug, info, warn,
/// error or off, got 'x'".
void set_level(const std::string& level);
/// Adds a file (its folder is created when missing) that gets every message at the logger's level with an ISO 8601 UTC timestamp and the
/// level ("2026-12-15T03:05:02.123Z warn ..."), appended and flushed per message. The terminal shows
/// the messages as they are, without timestamps. @throws InputError "--log-file <file>: cannot open: ...".
void add_file(const std::string& file);

}  // namespace humanpt::logging
