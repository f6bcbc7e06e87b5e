#include "storage/point_reuse.hpp"

#include <fmt/format.h>

#include "storage/schema.hpp"

namespace ctrlsweep::storage {
namespace {

constexpr std::int64_t kOffersPerTransaction = 65'536;

}  // namespace

std::vector<std::int64_t> reuse_sources(const Database& db, std::int64_t sweep_id, std::string_view scenario,
                                        std::string_view engine_version) {
  Statement s = db.prepare("SELECT id FROM sweeps WHERE id <> ?1 AND scenario = ?2 AND engine_version = ?3 ORDER BY id");
  s.bind(1, sweep_id).bind(2, scenario).bind(3, engine_version);
  std::vector<std::int64_t> ids;
  while (s.step()) ids.push_back(s.column_int(0));
  return ids;
}

StoredPointReuse::StoredPointReuse(Database& db, std::int64_t sweep_id, Family family, std::vector<std::int64_t> sources)
    : db_(db), sweep_id_(sweep_id), family_(family), sources_(std::move(sources)) {
  // Keyed by point_key first: copy() scans the sources' rows and looks each key up here.
  db_.execute(
      "DROP TABLE IF EXISTS temp.reuse_offers;\n"
      "CREATE TEMP TABLE reuse_offers (point_key TEXT NOT NULL, point_index INTEGER NOT NULL, params TEXT NOT NULL, "
      "PRIMARY KEY (point_key, point_index)) WITHOUT ROWID;");
  insert_offer_ = db_.prepare("INSERT OR IGNORE INTO temp.reuse_offers (point_key, point_index, params) VALUES (?, ?, ?)");
}

StoredPointReuse::~StoredPointReuse() {
  try {
    insert_offer_ = Statement();
    if (offering_) db_.execute("ROLLBACK");
    db_.execute("DROP TABLE IF EXISTS temp.reuse_offers");
  } catch (...) {  // a destructor does not throw; the temporary table dies with the connection
  }
}

void StoredPointReuse::offer(std::int64_t point_index, std::string_view key, std::string_view params_json) {
  // A deferred transaction that writes only the temporary table takes no lock on the file.
  if (!offering_) {
    db_.execute("BEGIN");
    offering_ = true;
  }
  insert_offer_.bind(1, key).bind(2, point_index).bind(3, params_json);
  insert_offer_.run();
  if (++offers_in_transaction_ >= kOffersPerTransaction) close_offers();
}

void StoredPointReuse::close_offers() {
  if (!offering_) return;
  db_.execute("COMMIT");
  offering_ = false;
  offers_in_transaction_ = 0;
}

std::string StoredPointReuse::matches_sql() const {
  std::string rows;
  for (const std::int64_t source : sources_) rows += fmt::format("{}{}", rows.empty() ? "" : " OR ", sweep_rows(source, "r"));
  return fmt::format(
      "FROM main.{} AS r JOIN temp.reuse_offers AS o ON o.point_key = r.point_key "
      "JOIN main.sweeps AS s ON s.id = r.sweep_id WHERE ({}) AND r.status = 'ok'",
      results_table(family_), rows);
}

std::map<std::int64_t, std::int64_t> StoredPointReuse::count_by_block(std::int64_t block_size) {
  close_offers();
  Statement count = db_.prepare(
      fmt::format("SELECT o.point_index / ?1 AS block, count(DISTINCT o.point_index) {} GROUP BY block", matches_sql()));
  count.bind(1, block_size);
  std::map<std::int64_t, std::int64_t> blocks;
  while (count.step()) blocks[count.column_int(0)] = count.column_int(1);
  return blocks;
}

std::int64_t StoredPointReuse::copy() {
  close_offers();
  const std::string table = results_table(family_);
  // Every column of the results table but those the copy sets itself, in table order.
  std::string columns, source_columns;
  {
    Statement info = db_.prepare(fmt::format("PRAGMA main.table_info({})", table));
    while (info.step()) {
      const std::string column = info.column_text(1);
      if (column == "row_id" || column == "sweep_id" || column == "point_index" || column == "params" ||
          column == "reused_from") {
        continue;
      }
      columns += fmt::format(", \"{}\"", column);
      source_columns += fmt::format(", r.\"{}\"", column);
    }
  }
  Transaction transaction(db_);
  Statement insert = db_.prepare(fmt::format(
      "INSERT INTO main.{0} (row_id, sweep_id, point_index, params, reused_from{1}) "
      "SELECT ?1 * {2} + o.point_index, ?1, o.point_index, o.params, coalesce(r.reused_from, s.name){3} {4} "
      "ON CONFLICT DO NOTHING",
      table, columns, kPointsPerSweep, source_columns, matches_sql()));
  insert.bind(1, sweep_id_);
  insert.run();
  const std::int64_t copied = db_.changes();
  transaction.commit();
  db_.execute("DELETE FROM temp.reuse_offers");
  return copied;
}

}  // namespace ctrlsweep::storage
