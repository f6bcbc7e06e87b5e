#pragma once
// What a report reads from a results database: each sweep's identity, progress and
// grid, and its points (grid values, status and the requested metrics).

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/database.hpp"

namespace ctrlsweep::reports {

struct SweepInfo {
  std::int64_t id = 0;
  std::string name, scenario, family, description, status, view;
  std::int64_t total = 0, ok = 0, failed = 0;
  nlohmann::json grid;  // sweeps.grid: method_parameter, methods, axes, dimensions
  bool partial() const { return ok + failed < total; }
  std::vector<std::string> numeric_axes() const { return axes(true); }  // all values numbers
  std::vector<std::string> text_axes() const { return axes(false); }
  std::vector<std::string> axes(bool numeric) const;
  // The position of `method` in grid["methods"] (their count when it is not there): what
  // gives a method the same marker or dash in every figure of the sweep.
  std::size_t method_index(const std::string& method) const;
};

struct PointRow {
  std::int64_t index = 0;
  std::string method, status;
  nlohmann::json grid;          // the point's grid values (method included)
  std::vector<double> metrics;  // NaN for NULL
};

// Every sweep of the file. The grid description is validated (a results file may come
// from anyone): an object with "axes" (objects with a "key" string and a "values" array of
// numbers, strings or booleans), "methods" (strings) and "method_parameter" (a string);
// anything else throws InputError naming the file, the sweep and what is wrong, so that
// every later read of those keys is safe.
std::vector<SweepInfo> load_sweeps(const storage::Database& db);

// JSON text from a results file, parsed with its nesting bounded first (the parser
// recurses: 200,000 levels would overflow the stack), at most kMaxStoredJsonDepth levels.
// Throws InputError "WHAT: ..." when it is deeper, not JSON, or (`object`) not an object.
inline constexpr int kMaxStoredJsonDepth = 32;
nlohmann::json parse_stored_json(std::string_view text, const std::string& what, bool object = true);

// Every stored point of the sweep with the given view columns as metrics.
std::vector<PointRow> load_points(const storage::Database& db, const SweepInfo& sweep,
                                  const std::vector<std::string>& metrics);

// Compact label of grid values: "w_d=100, l=1" (the keys listed, in order).
std::string grid_label(const nlohmann::json& grid, const std::vector<std::string>& keys);

}  // namespace ctrlsweep::reports
