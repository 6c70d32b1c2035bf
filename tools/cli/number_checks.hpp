#pragma once
// Checks for the tools' numeric options. CLI11's own PositiveNumber and NonNegativeNumber name
// the range they test in their message, "Value -1 not in range 0.000000 to 1797...": these say
// what is wrong with the value instead ("--traffic: -1 is negative").

#include <CLI/CLI.hpp>

namespace saloam::cli {

/// A number above 0.
CLI::Validator positive_number();
/// A number of 0 or more.
CLI::Validator non_negative_number();

}  // namespace saloam::cli
