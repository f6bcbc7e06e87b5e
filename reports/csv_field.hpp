#pragma once
// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break, with
// quotes doubled; and a text cell from a file made safe to open and to print first.
// Shared by `ctrlsweep query --format csv` and the report's CSV tables.

#include <string>

#include "reports/text_encoding.hpp"

namespace ctrlsweep::reports {

inline std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// A text cell from a results file as one CSV field: its control characters made visible
// (terminal_text, line breaks kept), a leading formula character defused
// (spreadsheet_text), then quoted as needed. Numbers go through csv_field alone.
inline std::string csv_text_field(const std::string& text) {
  return csv_field(spreadsheet_text(terminal_text(text, /*keep_line_breaks=*/true)));
}

}  // namespace ctrlsweep::reports
