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

}  // namespace ctrlsweep::cli
