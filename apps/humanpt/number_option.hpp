#pragma once
// A CLI11 check that a numeric option is finite and in its range. CLI11's PositiveNumber and Range let
// "nan" through (every comparison with NaN is false), and "inf" passes PositiveNumber.
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <CLI/CLI.hpp>

namespace humanpt::cli {

/// Validator for `->check(NumberIn(range))`: the option's text must parse as a whole to a number in
/// `range`; otherwise CLI11 reports "--name: expected <range>, got '<text>'" and exits with its usage code.
inline CLI::Validator NumberIn(const NumberRange& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        try {
          parse_number(text, range, "");
        } catch (const InputError& e) {
          return std::string(e.what()).substr(2);  // drop the ": " of the empty location
        }
        return "";
      },
      range.describe());
}

}  // namespace humanpt::cli
