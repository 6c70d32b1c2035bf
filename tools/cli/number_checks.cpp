#include "tools/cli/number_checks.hpp"

#include <cmath>
#include <string>

namespace saloam::cli {
namespace {

// The value as CLI11 will convert it: a finite double, or the reason it is none.
bool parse(const std::string& text, double& value, std::string& error) {
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return true;
  } catch (const std::exception&) {
  }
  error = "'" + text + "' is not a number";
  return false;
}

// A check that accepts the numbers `ok` accepts; "TEXT<wrong>" for the others.
CLI::Validator number_check(bool (*ok)(double), const char* wrong, const char* name) {
  return CLI::Validator(
      [ok, wrong](std::string& text) -> std::string {
        double value = 0.0;
        std::string error;
        if (!parse(text, value, error)) return error;
        return ok(value) ? std::string() : text + wrong;
      },
      name);
}

}  // namespace

CLI::Validator positive_number() {
  return number_check([](double value) { return value > 0.0; }, " is not above 0", "POSITIVE");
}

CLI::Validator non_negative_number() {
  return number_check([](double value) { return value >= 0.0; }, " is negative", "NONNEGATIVE");
}

}  // namespace saloam::cli
