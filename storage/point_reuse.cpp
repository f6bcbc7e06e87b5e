#include "storage/point_reuse.hpp"

#include <fmt/format.h>

#include "storage/schema.hpp"

namespace ctrlsweep::storage {

std::vector<std::int64_t> reuse_sources(const Database& db, std::int64_t sweep_id, std::string_view scenario,
                                        std::string_view engine_version) {
  Statement s = db.prepare("SELECT id FROM sweeps WHERE id <> ?1 AND scenario = ?2 AND engine_version = ?3 ORDER BY id");
  s.bind(1, sweep_id).bind(2, scenario).bind(3, engine_version);
  std::vector<std::int64_t> ids;
  while (s.step()) ids.push_back(s.column_int(0));
  return ids;
}

StoredPointReuse::StoredPointReuse(const Database& db, std::int64_t sweep_id, Family family,
                                   const std::vector<std::int64_t>& sources)
    : sweep_id_(sweep_id), family_(family) {
  for (const std::int64_t source : sources) {
    Statement s = db.prepare(fmt::format("SELECT point_key, row_id FROM main.{} WHERE {} AND status = 'ok'",
                                         results_table(family_), sweep_rows(source)));
    while (s.step()) rows_.emplace(s.column_text(0), s.column_int(1));
  }
}

std::optional<std::int64_t> StoredPointReuse::find(const std::string& key) const {
  const auto it = rows_.find(key);
  return it == rows_.end() ? std::nullopt : std::optional<std::int64_t>(it->second);
}

std::int64_t StoredPointReuse::copy(Database& db, const std::vector<PointCopy>& copies) const {
  if (copies.empty()) return 0;
  const std::string table = results_table(family_);
  // Every column of the results table but those the copy sets itself, in table order.
  std::string columns, source_columns;
  for (const std::string& column : table_columns(db, table, {"row_id", "sweep_id", "point_index", "params", "reused_from"})) {
    columns += fmt::format(", \"{}\"", column);
    source_columns += fmt::format(", r.\"{}\"", column);
  }
  Transaction transaction(db);
  Statement insert = db.prepare(fmt::format(
      "INSERT INTO main.{0} (row_id, sweep_id, point_index, params, reused_from{1}) "
      "SELECT ?1 * {2} + ?2, ?1, ?2, ?3, coalesce(r.reused_from, s.name){3} "
      "FROM main.{0} AS r JOIN main.sweeps AS s ON s.id = r.sweep_id WHERE r.row_id = ?4 "
      "ON CONFLICT DO NOTHING",
      table, columns, kPointsPerSweep, source_columns));
  std::int64_t copied = 0;
  for (const PointCopy& c : copies) {
    insert.bind(1, sweep_id_).bind(2, c.point_index).bind_static(3, c.params_json).bind(4, c.source_row);
    insert.run();
    copied += db.changes();
  }
  insert = Statement();
  transaction.commit();
  return copied;
}

}  // namespace ctrlsweep::storage
