#pragma once
// TextTable: a plain aligned text table for the CLI's human-readable output. Every cell
// is rendered with its control characters shown visibly (reports::terminal_text): cells
// often hold text from a results file.

#include <string>
#include <vector>

namespace ctrlsweep::cli {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> headers) : headers_(std::move(headers)) {}
  void add_row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string render() const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// Compact number formatting for tables: 6 significant digits, "-" for NaN.
std::string format_number(double value, int significant = 6);

}  // namespace ctrlsweep::cli
