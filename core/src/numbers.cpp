#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace humanpt {
namespace {

std::string shortest(double v) {
  char buf[40];
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  // The shortest text that reads back as v, for messages ("0.1", not "0.10000000000000001").
  for (int p = 1; p <= 17; ++p) {
    char t[40];
    std::snprintf(t, sizeof t, "%.*g", p, v);
    if (std::strtod(t, nullptr) == v || !std::isfinite(v)) return t;
  }
  return buf;
}

constexpr double kLowest = -std::numeric_limits<double>::max();
constexpr double kHighest = std::numeric_limits<double>::max();

}  // namespace

bool NumberRange::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  return v <= max;
}

std::string NumberRange::describe() const {
  if (min == kLowest && max == kHighest) return "a finite number";
  if (max == kHighest) return std::string("a finite number ") + (min_open ? "> " : ">= ") + shortest(min);
  if (min == kLowest) return "a finite number <= " + shortest(max);
  return std::string("a number in ") + (min_open ? "(" : "[") + shortest(min) + ", " + shortest(max) + "]";
}

std::string number_problem(double v, const NumberRange& r) {
  if (r.contains(v)) return "";
  return "expected " + r.describe() + ", got " + shortest(v);
}

double check_number(double v, const NumberRange& r, const std::string& where) {
  const std::string problem = number_problem(v, r);
  if (!problem.empty()) throw InputError(where + ": " + problem);
  return v;
}

double parse_number(const std::string& text, const NumberRange& r, const std::string& where) {
  const auto b = text.find_first_not_of(" \t\r");
  const auto e = text.find_last_not_of(" \t\r");
  const std::string t = b == std::string::npos ? "" : text.substr(b, e - b + 1);
  auto refuse = [&] { throw InputError(where + ": expected " + r.describe() + ", got '" + t + "'"); };
  if (t.empty()) refuse();
  // Decimal only: strtod also reads hexadecimal ("0x1p3" is 8), which no file or option of ours writes.
  if (t.find_first_of("xX") != std::string::npos) refuse();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  // ERANGE with a huge value is an overflow (1e400); with a tiny one an underflow, which is a fine 0.
  if (end != t.c_str() + t.size() || (errno == ERANGE && std::abs(v) > 1) || !r.contains(v)) refuse();
  return v;
}

}  // namespace humanpt
