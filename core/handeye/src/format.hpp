#pragma once
// printf into a std::string, for the report's and the solver's messages (at most 511 characters).
#include <cstdarg>
#include <cstdio>
#include <string>

namespace humanpt::handeye::detail {

inline std::string format(const char* f, ...) __attribute__((format(printf, 1, 2)));
inline std::string format(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

}  // namespace humanpt::handeye::detail
