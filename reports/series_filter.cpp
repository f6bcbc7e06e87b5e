#include "reports/series_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep::reports {
namespace {

// The whole text as a finite number, or false.
bool as_number(const std::string& text, double& value) {
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(value);
}

}  // namespace

bool SeriesFilter::matches(const nlohmann::json& v, const std::string& wanted) {
  if (v.is_string()) return v.get<std::string>() == wanted;
  double x = 0.0;
  if (!v.is_number() || !as_number(wanted, x)) return false;
  const double y = v.get<double>();
  return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));  // relative: rtol=1e-10 is not 1e-9
}

SeriesFilter::SeriesFilter(const std::vector<std::string>& texts) {
  for (const std::string& text : texts) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
      throw InputError(fmt::format("--show '{}': expected KEY=VALUE[,VALUE...], e.g. --show k=1,2", text));
    }
    ShownValues shown{text.substr(0, eq), {}};
    const std::string list = text.substr(eq + 1);
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = list.find(',', start);
      std::string value = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (value.empty()) throw InputError(fmt::format("--show '{}': an empty value in the list", text));
      shown.values.push_back(std::move(value));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const auto same_key = [&](const ShownValues& s) { return s.key == shown.key; };
    if (std::any_of(shown_.begin(), shown_.end(), same_key)) {
      throw InputError(fmt::format("--show '{}': {} is already shown; list every value in one --show", text, shown.key));
    }
    shown_.push_back(std::move(shown));
  }
}

bool SeriesFilter::keeps(const nlohmann::json& grid) const {
  for (const ShownValues& s : shown_) {
    if (!grid.is_object() || !grid.contains(s.key)) continue;
    const nlohmann::json& v = grid[s.key];
    if (std::none_of(s.values.begin(), s.values.end(), [&](const std::string& w) { return matches(v, w); })) return false;
  }
  return true;
}

std::string SeriesFilter::description() const {
  std::vector<std::string> parts;
  for (const ShownValues& s : shown_) parts.push_back(fmt::format("{} = {}", s.key, fmt::join(s.values, ", ")));
  return fmt::format("{}", fmt::join(parts, "; "));
}

}  // namespace ctrlsweep::reports
