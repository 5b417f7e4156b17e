// Numbers from users: finite and in range, with the place and the expectation in the message.
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/numbers.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace humanpt;

namespace {

std::string parse_error(const std::string& text, const NumberRange& r) {
  try {
    parse_number(text, r, "f.csv:7: column 'x_mm'");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(NumberRange, DescribesItself) {
  EXPECT_EQ(NumberRange::finite().describe(), "a finite number");
  EXPECT_EQ(NumberRange::positive().describe(), "a finite number > 0");
  EXPECT_EQ(NumberRange::non_negative().describe(), "a finite number >= 0");
  EXPECT_EQ(NumberRange::positive(1000).describe(), "a number in (0, 1000]");
  EXPECT_EQ(NumberRange::closed(-0.5, 2.25).describe(), "a number in [-0.5, 2.25]");
}

TEST(NumberRange, RefusesNonFiniteAndOutsideValues) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const NumberRange& r : {NumberRange::finite(), NumberRange::positive(), NumberRange::closed(-1, 1)}) {
    EXPECT_FALSE(r.contains(nan));
    EXPECT_FALSE(r.contains(inf));
    EXPECT_FALSE(r.contains(-inf));
  }
  EXPECT_FALSE(NumberRange::positive().contains(0));
  EXPECT_TRUE(NumberRange::non_negative().contains(0));
  EXPECT_TRUE(NumberRange::closed(-1, 1).contains(-1));
  EXPECT_FALSE(NumberRange::closed(-1, 1).contains(1.0000001));
  EXPECT_EQ(number_problem(nan, NumberRange::positive()), "expected a finite number > 0, got nan");
  EXPECT_EQ(number_problem(-5, NumberRange::non_negative()), "expected a finite number >= 0, got -5");
  EXPECT_EQ(number_problem(0.1, NumberRange::positive()), "");
}

TEST(ParseNumber, ReadsWholeFieldsOnly) {
  EXPECT_DOUBLE_EQ(parse_number(" 12.5\r", NumberRange::finite(), "x"), 12.5);
  EXPECT_DOUBLE_EQ(parse_number("-3e2", NumberRange::finite(), "x"), -300);
  EXPECT_EQ(parse_number("1e-400", NumberRange::finite(), "x"), 0.0);  // underflow is a fine zero
  const NumberRange pos = NumberRange::closed(-1e6, 1e6);
  EXPECT_EQ(parse_error("nan", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got 'nan'");
  EXPECT_EQ(parse_error("-inf", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got '-inf'");
  EXPECT_EQ(parse_error("1e400", NumberRange::finite()), "f.csv:7: column 'x_mm': expected a finite number, got '1e400'");
  EXPECT_EQ(parse_error("1e308", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got '1e308'");
  EXPECT_EQ(parse_error("12abc", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got '12abc'");
  EXPECT_EQ(parse_error("", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got ''");
  // Hexadecimal (strtod reads it: "0x1p3" is 8) is not a decimal number (found by scripts/nonfinite_sweep.sh).
  EXPECT_EQ(parse_error("0x1p3", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got '0x1p3'");
  EXPECT_EQ(parse_error("-0X10", pos), "f.csv:7: column 'x_mm': expected a number in [-1000000, 1000000], got '-0X10'");
}

TEST(ConfigNumbers, RangeErrorNamesFileLineKeyAndRange) {
  const Config c = Config::from_string("run:\n  period_s: 0.028\n  settle_s: -5\n  gain: .nan\n", "run.yaml");
  const ConfigNode run = c.section("run");
  EXPECT_DOUBLE_EQ(run.get_number("period_s", 1, NumberRange::positive(1)), 0.028);
  EXPECT_DOUBLE_EQ(run.get_number("absent", 2.5, NumberRange::positive()), 2.5);
  try {
    run.get_number("settle_s", 0, NumberRange::non_negative(600));
    FAIL() << "settle_s: -5 accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "run.yaml:3: run.settle_s: expected a number in [0, 600], got -5");
  }
  try {
    run.require_number("gain", NumberRange::finite());
    FAIL() << "gain: .nan accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "run.yaml:4: run.gain: expected a number, got \".nan\"");
  }
  try {
    run.require_number("missing", NumberRange::positive());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "run.yaml:2: run.missing: missing required key (expected a finite number > 0)");
  }
}
