#include "engine/scenario/number_list.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

std::string_view strip(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool parse_real(std::string_view entry, double& value) {
  const char* begin = entry.data();
  const char* end = entry.data() + entry.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return begin != end && ec == std::errc() && ptr == end;
}

// Splits a comma-separated list into stripped entries; an empty list or entry is an error.
std::vector<std::string_view> split_entries(std::string_view text, std::string_view option) {
  if (strip(text).empty()) throw InputError(fmt::format("{}: empty list", option));
  std::vector<std::string_view> entries;
  std::size_t position = 0;
  for (int index = 1;; ++index) {
    const std::size_t comma = text.find(',', position);
    const std::string_view entry =
        strip(text.substr(position, comma == std::string_view::npos ? std::string_view::npos
                                                                     : comma - position));
    if (entry.empty()) {
      throw InputError(fmt::format("{}: entry {} of '{}' is empty", option, index, text));
    }
    entries.push_back(entry);
    if (comma == std::string_view::npos) break;
    position = comma + 1;
  }
  return entries;
}

}  // namespace

std::vector<double> parse_number_list(std::string_view text, std::string_view option) {
  if (strip(text).empty()) throw InputError(fmt::format("{}: empty coefficient list", option));
  std::vector<double> values;
  int index = 0;
  for (const std::string_view entry : split_entries(text, option)) {
    ++index;
    double value = 0.0;
    if (!parse_real(entry, value)) {
      throw InputError(fmt::format("{}: entry {} ('{}') is not a number", option, index, entry));
    }
    if (!std::isfinite(value)) {
      throw InputError(fmt::format("{}: entry {} ('{}') is not finite", option, index, entry));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<std::complex<double>> parse_complex_list(std::string_view text, std::string_view option) {
  std::vector<std::complex<double>> values;
  int index = 0;
  for (const std::string_view entry : split_entries(text, option)) {
    ++index;
    const auto bad = [&] {
      return InputError(fmt::format("{}: entry {} ('{}') is not a number such as -1+2j", option,
                                    index, entry));
    };
    double re = 0.0, im = 0.0;
    if (entry.back() == 'j' || entry.back() == 'i') {
      const std::string_view body = entry.substr(0, entry.size() - 1);
      // The imaginary part starts at the last sign that is not an exponent's.
      std::size_t split = 0;
      for (std::size_t i = body.size(); i-- > 1;) {
        if ((body[i] == '+' || body[i] == '-') && body[i - 1] != 'e' && body[i - 1] != 'E') {
          split = i;
          break;
        }
      }
      std::string_view imag = strip(body.substr(split));
      if (split > 0 && !parse_real(strip(body.substr(0, split)), re)) throw bad();
      if (imag == "" || imag == "+") imag = "1";
      if (imag == "-") im = -1.0;
      else if (!parse_real(imag, im)) throw bad();
    } else if (!parse_real(entry, re)) {
      throw bad();
    }
    if (!std::isfinite(re) || !std::isfinite(im)) {
      throw InputError(fmt::format("{}: entry {} ('{}') is not finite", option, index, entry));
    }
    values.emplace_back(re, im);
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

}  // namespace ctrlsweep
