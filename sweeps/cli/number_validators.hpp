#pragma once
// CLI11 validators for numeric options. CLI11 converts "inf", "nan" and "1e999" to
// doubles without complaint; every floating-point option of ctrlsweep must be finite,
// and an out-of-range value is bad input (exit 2), never a failure further in.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace ctrlsweep::cli {

// A finite number (optionally > 0).
inline CLI::Validator finite_number(bool positive = false) {
  return CLI::Validator(
      [positive](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a number";
        if (!std::isfinite(value)) return "'" + text + "' is not a finite number";
        if (positive && !(value > 0.0)) return "'" + text + "' must be > 0";
        return {};
      },
      positive ? "FINITE > 0" : "FINITE");
}

// A whole number in [min, max] ("'abc' is not a whole number", not CLI11's "Value abc not
// in range").
inline CLI::Validator whole_number(long long min, long long max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        long long value = 0;
        if (!CLI::detail::lexical_cast(text, value)) return "'" + text + "' is not a whole number";
        if (value < min || value > max) {
          return "'" + text + "' is out of range: " + std::to_string(min) + " to " + std::to_string(max);
        }
        return {};
      },
      "INT in [" + std::to_string(min) + " - " + std::to_string(max) + "]");
}

}  // namespace ctrlsweep::cli
