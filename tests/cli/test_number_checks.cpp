// The tools' numeric option checks: what they accept, and messages that say what is wrong.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/cli/number_checks.hpp"

namespace saloam::cli {
namespace {

// Parses `--value TEXT` with the check; the error message, empty when accepted.
std::string parse(const CLI::Validator& check, const std::string& text) {
  CLI::App app;
  double value = 0.0;
  app.add_option("--value", value)->check(check);
  std::vector<std::string> args{text, "--value"};  // CLI11 parses a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

TEST(NumberChecks, PositiveTakesNumbersAboveZero) {
  EXPECT_EQ(parse(positive_number(), "0.5"), "");
  EXPECT_EQ(parse(positive_number(), "3"), "");
  EXPECT_EQ(parse(positive_number(), "1e-9"), "");
  EXPECT_EQ(parse(positive_number(), "0"), "--value: 0 is not above 0");
  EXPECT_EQ(parse(positive_number(), "-3"), "--value: -3 is not above 0");
  EXPECT_EQ(parse(positive_number(), "abc"), "--value: 'abc' is not a number");
  EXPECT_EQ(parse(positive_number(), "2x"), "--value: '2x' is not a number");
  EXPECT_EQ(parse(positive_number(), "inf"), "--value: 'inf' is not a number");
  EXPECT_EQ(parse(positive_number(), "nan"), "--value: 'nan' is not a number");
}

TEST(NumberChecks, NonNegativeTakesZeroAndAbove) {
  EXPECT_EQ(parse(non_negative_number(), "0"), "");
  EXPECT_EQ(parse(non_negative_number(), "2.5"), "");
  EXPECT_EQ(parse(non_negative_number(), "-1"), "--value: -1 is negative");
  EXPECT_EQ(parse(non_negative_number(), ""), "--value: '' is not a number");
}

}  // namespace
}  // namespace saloam::cli
