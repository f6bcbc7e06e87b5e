#include "sweeps/cli/text_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "reports/text_encoding.hpp"

namespace ctrlsweep::cli {

std::string TextTable::render() const {
  // Every cell as a terminal shows it safely: text from a results file (a sweep's name, a
  // query's cells) may hold escape sequences.
  const auto safe = [](const std::vector<std::string>& cells) {
    std::vector<std::string> out;
    for (const std::string& c : cells) out.push_back(reports::terminal_text(c));
    return out;
  };
  const std::vector<std::string> headers = safe(headers_);
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : rows_) rows.push_back(safe(row));
  std::vector<std::size_t> widths(headers.size());
  for (std::size_t i = 0; i < headers.size(); ++i) widths[i] = headers[i].size();
  for (const auto& row : rows) {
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
  append_row(headers);
  for (std::size_t i = 0; i < widths.size(); ++i) {
    out += std::string(widths[i], '-');
    out += i + 1 < widths.size() ? "  " : "\n";
  }
  for (const auto& row : rows) append_row(row);
  return out;
}

std::string format_number(double value, int significant) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.{}g}", value, significant);
}

}  // namespace ctrlsweep::cli
