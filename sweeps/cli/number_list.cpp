#include "sweeps/cli/number_list.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "engine/input_error.hpp"

namespace ctrlsweep::cli {
namespace {

std::string_view strip(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<double> parse_number_list(std::string_view text, std::string_view option) {
  if (strip(text).empty()) throw InputError(fmt::format("{}: empty coefficient list", option));
  std::vector<double> values;
  std::size_t position = 0;
  for (int index = 1;; ++index) {
    const std::size_t comma = text.find(',', position);
    const std::string_view entry =
        strip(text.substr(position, comma == std::string_view::npos ? std::string_view::npos
                                                                     : comma - position));
    if (entry.empty()) {
      throw InputError(fmt::format("{}: entry {} of '{}' is empty", option, index, text));
    }
    double value = 0.0;
    const char* begin = entry.data();
    const char* end = entry.data() + entry.size();
    if (*begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || ptr != end) {
      throw InputError(fmt::format("{}: entry {} ('{}') is not a number", option, index, entry));
    }
    if (!std::isfinite(value)) {
      throw InputError(fmt::format("{}: entry {} ('{}') is not finite", option, index, entry));
    }
    values.push_back(value);
    if (comma == std::string_view::npos) break;
    position = comma + 1;
  }
  return values;
}

Polynomial parse_polynomial(std::string_view text, std::string_view option) {
  const std::vector<double> highest_first = parse_number_list(text, option);
  if (highest_first.front() == 0.0) {
    throw InputError(fmt::format("{}: leading coefficient is zero in '{}' (write the polynomial "
                                 "highest power first without leading zeros)",
                                 option, text));
  }
  return Polynomial::from_highest_first(highest_first);
}

}  // namespace ctrlsweep::cli
