#include "reports/report_data.hpp"

#include <cmath>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_name.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep::reports {

std::size_t SweepInfo::method_index(const std::string& method) const {
  std::size_t i = 0;
  for (const auto& m : grid["methods"]) {
    if (m == method) return i;
    ++i;
  }
  return i;
}

std::vector<std::string> SweepInfo::axes(bool numeric) const {
  std::vector<std::string> keys;
  for (const auto& axis : grid["axes"]) {
    bool all_numbers = !axis["values"].empty();
    for (const auto& v : axis["values"]) all_numbers &= v.is_number();
    if (all_numbers == numeric) keys.push_back(axis["key"].get<std::string>());
  }
  return keys;
}

nlohmann::json parse_stored_json(std::string_view text, const std::string& what, bool object) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') {
      if (++depth > kMaxStoredJsonDepth) {
        throw InputError(fmt::format("{}: JSON nested more than {} levels deep; refusing to read it", what, kMaxStoredJsonDepth));
      }
    }
    if (c == ']' || c == '}') --depth;
  }
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) throw InputError(fmt::format("{}: not valid JSON", what));
  if (object && !value.is_object()) throw InputError(fmt::format("{}: not a JSON object", what));
  return value;
}

namespace {

// The grid description's shape (load_sweeps), or a message saying what is wrong.
std::string grid_problem(const nlohmann::json& grid) {
  if (!grid.contains("axes") || !grid["axes"].is_array()) return "has no \"axes\" array";
  for (std::size_t i = 0; i < grid["axes"].size(); ++i) {
    const nlohmann::json& axis = grid["axes"][i];
    if (!axis.is_object()) return fmt::format("axes[{}] is not an object", i);
    if (!axis.contains("key") || !axis["key"].is_string()) return fmt::format("axes[{}] has no \"key\" string", i);
    if (!axis.contains("values") || !axis["values"].is_array()) {
      return fmt::format("axes[{}] (key {:?}) has no \"values\" array", i, axis["key"].get<std::string>().substr(0, 40));
    }
    for (const nlohmann::json& v : axis["values"]) {
      if (!v.is_number() && !v.is_string() && !v.is_boolean()) {
        return fmt::format("axes[{}] (key {:?}) has a value that is not a number, a string or a boolean", i,
                           axis["key"].get<std::string>().substr(0, 40));
      }
    }
  }
  if (!grid.contains("methods") || !grid["methods"].is_array()) return "has no \"methods\" array";
  for (const nlohmann::json& m : grid["methods"]) {
    if (!m.is_string()) return "has a method that is not a string";
  }
  if (!grid.contains("method_parameter") || !grid["method_parameter"].is_string()) {
    return "has no \"method_parameter\" string";
  }
  return "";
}

}  // namespace

std::vector<SweepInfo> load_sweeps(const storage::Database& db) {
  std::vector<SweepInfo> all;
  for (const storage::SweepProgress& p : storage::sweep_progress(db)) {
    // A results file may come from anyone: its names become file names and anchors,
    // its family a view name in SQL, so both are held to the rules a spec follows.
    if (!storage::is_valid_sweep_name(p.name)) {
      throw InputError(fmt::format("{}: sweep {} has the name {:?}, which no spec can give ({}); refusing to report on it",
                                   db.path(), p.id, p.name.substr(0, 80), storage::sweep_name_rule()));
    }
    (void)parse_family(p.family);
    SweepInfo info;
    info.id = p.id;
    info.name = p.name;
    info.scenario = p.scenario;
    info.family = p.family;
    info.status = p.status;
    info.view = "v_" + p.family;
    info.total = p.total;
    info.ok = p.ok;
    info.failed = p.failed;
    storage::Statement s = db.prepare("SELECT description, grid FROM sweeps WHERE id = ?");
    s.bind(1, p.id);
    if (s.step()) {
      info.description = s.column_text(0);
      const std::string what = fmt::format("{}: sweep '{}': its grid description", db.path(), p.name);
      info.grid = parse_stored_json(s.column_text(1), what);
      if (const std::string problem = grid_problem(info.grid); !problem.empty()) {
        throw InputError(fmt::format("{} {}", what, problem));
      }
    }
    all.push_back(std::move(info));
  }
  return all;
}

std::vector<PointRow> load_points(const storage::Database& db, const SweepInfo& sweep,
                                  const std::vector<std::string>& metrics) {
  std::string columns;
  for (const auto& m : metrics) columns += fmt::format(", r.\"{}\"", m);
  storage::Statement s = db.prepare(fmt::format(
      "SELECT r.point_index, r.point_method, r.status, r.params{} FROM {} AS r "
      "WHERE {} ORDER BY r.row_id",
      columns, storage::results_table(parse_family(sweep.family)), storage::sweep_rows(sweep.id, "r")));
  std::vector<PointRow> rows;
  while (s.step()) {
    PointRow row;
    row.index = s.column_int(0);
    row.method = s.column_text(1);
    row.status = s.column_text(2);
    row.grid = parse_stored_json(s.column_text(3), fmt::format("{}: sweep '{}', point {}: its parameters", db.path(),
                                                                 sweep.name, row.index));
    for (std::size_t m = 0; m < metrics.size(); ++m) {
      const int c = static_cast<int>(4 + m);
      row.metrics.push_back(s.is_null(c) ? NAN : s.column_double(c));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string grid_label(const nlohmann::json& grid, const std::vector<std::string>& keys) {
  std::string label;
  for (const auto& k : keys) {
    if (!grid.contains(k)) continue;
    const auto& v = grid[k];
    label += fmt::format("{}{}={}", label.empty() ? "" : ", ", k,
                         v.is_string() ? v.get<std::string>() : v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : v.dump());
  }
  return label;
}

}  // namespace ctrlsweep::reports
