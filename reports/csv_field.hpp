#pragma once
// One CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break, with
// quotes doubled. Shared by `ctrlsweep query --format csv` and the report's CSV tables.

#include <string>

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

}  // namespace ctrlsweep::reports
