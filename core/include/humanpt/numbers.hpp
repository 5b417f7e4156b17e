#pragma once
// Checks of numbers that come from a user (a file, a command-line option): finite and within the range
// the value allows, with a message that says where the number came from and what was expected.
#include <limits>
#include <string>

namespace humanpt {

/// The values a number may take: finite and in [min, max] (or (min, max] when min_open).
struct NumberRange {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_open = false;  ///< true: min itself is excluded ("> 0")

  /// Any finite number.
  static NumberRange finite() { return {}; }
  /// Finite and > 0 (up to `max`).
  static NumberRange positive(double max = std::numeric_limits<double>::max()) { return {0, max, true}; }
  /// Finite and >= 0 (up to `max`).
  static NumberRange non_negative(double max = std::numeric_limits<double>::max()) { return {0, max, false}; }
  /// Finite and in [lo, hi].
  static NumberRange closed(double lo, double hi) { return {lo, hi, false}; }

  bool contains(double v) const;
  /// "a finite number", "a number > 0", "a number in [0, 180]", "a number in (0, 1000]", ...
  std::string describe() const;
};

/// Range of a position coordinate read from a file, mm: +-1e6 mm (1 km) holds any robot cell and keeps
/// squares and sums of coordinates far from overflow (a 1e308 there turns the path maths into NaN).
inline constexpr double kMaxCoordinate_mm = 1e6;
/// Range of an angle read from a file, deg: +-1e4 deg (about 28 turns). Recorded angles are within
/// +-180; larger ones are accepted (unwrapped angles) but not ones that lose all precision.
inline constexpr double kMaxAngle_deg = 1e4;

/// "" when `v` is in `r`, else "expected <r.describe()>, got <v>".
std::string number_problem(double v, const NumberRange& r);

/// Returns `v` when it is in `r`. @throws InputError "<where>: expected <range>, got <v>".
double check_number(double v, const NumberRange& r, const std::string& where);

/// Parses the whole of `text` (surrounding blanks allowed) as a decimal number in `r`. "nan", "inf",
/// an overflow (1e400) and trailing characters are refused.
/// @throws InputError "<where>: expected <range>, got '<text>'".
double parse_number(const std::string& text, const NumberRange& r, const std::string& where);

}  // namespace humanpt
