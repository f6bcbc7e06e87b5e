#include "sweeps/cli/text_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace ctrlsweep::cli {

std::string TextTable::render() const {
  std::vector<std::size_t> widths(headers_.size());
  for (std::size_t i = 0; i < headers_.size(); ++i) widths[i] = headers_[i].size();
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < row.size() && i < widths.size(); ++i) {
      widths[i] = std::max(widths[i], row[i].size());
    }
  }
  std::string out;
  const auto append_row = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (std::size_t i = 0; i < widths.size(); ++i) {
      const std::string& cell = i < cells.size() ? cells[i] : std::string();
      line += fmt::format("{:<{}}", cell, widths[i]);
      if (i + 1 < widths.size()) line += "  ";
    }
    line.erase(line.find_last_not_of(' ') + 1);  // no trailing blanks
    out += line + "\n";
  };
  append_row(headers_);
  for (std::size_t i = 0; i < widths.size(); ++i) {
    out += std::string(widths[i], '-');
    out += i + 1 < widths.size() ? "  " : "\n";
  }
  for (const auto& row : rows_) append_row(row);
  return out;
}

std::string format_number(double value, int significant) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.{}g}", value, significant);
}

}  // namespace ctrlsweep::cli
