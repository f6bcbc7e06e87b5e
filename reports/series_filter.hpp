#pragma once
// SeriesFilter: which points a report's figures draw, chosen by the reader
// (`ctrlsweep report --show KEY=V1,V2,...`, repeatable): a crowded figure keeps the series
// the reader wants, e.g. `--show k=1,2,3 --show base=butterworth6`. A point is drawn when,
// for every shown key its grid has, its value is one of the listed ones (numbers compared
// as numbers: "1" matches 1.0); a sweep without the key is unaffected. Tables, CSV files
// and findings always use every point. A value type: copyable, immutable once built.

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace ctrlsweep::reports {

struct ShownValues {
  std::string key;
  std::vector<std::string> values;
};

class SeriesFilter {
 public:
  SeriesFilter() = default;  // draws every point
  // Each text "KEY=V1,V2,...". Throws InputError naming the text when it has no key, no
  // value or an empty value, or when a key is given twice.
  explicit SeriesFilter(const std::vector<std::string>& texts);

  bool keeps(const nlohmann::json& grid) const;
  // Whether a grid value is the listed text `wanted` (numbers within 1e-9 relative).
  static bool matches(const nlohmann::json& value, const std::string& wanted);
  bool empty() const { return shown_.empty(); }
  const std::vector<ShownValues>& shown() const { return shown_; }
  // "k = 1, 2; base = butterworth6"
  std::string description() const;

 private:
  std::vector<ShownValues> shown_;
};

}  // namespace ctrlsweep::reports
