#include "storage/sweep_store.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "storage/schema.hpp"

namespace ctrlsweep::storage {

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::optional<std::int64_t> find_compatible_sweep(const Database& db, const SweepDefinition& d) {
  Statement find = db.prepare("SELECT id, spec_hash, engine_version, scenario FROM sweeps WHERE name = ?");
  find.bind(1, d.name);
  if (!find.step()) return std::nullopt;
  if (find.column_text(2) != d.engine_version) {
    throw InputError(fmt::format(
        "sweep '{}' in {} was computed by engine {}; this is engine {}: its results are not "
        "comparable. Give the sweep another name or use another database",
        d.name, db.path(), find.column_text(2), d.engine_version));
  }
  if (find.column_text(1) != d.spec_hash) {
    throw InputError(fmt::format(
        "sweep '{}' in {} has a different grid (scenario {}, spec hash {} vs {}): a resumed "
        "sweep must use the same spec. Give the changed spec another [sweep].name: the points it "
        "shares with this sweep are then copied from it, not recomputed",
        d.name, db.path(), find.column_text(3), find.column_text(1), d.spec_hash));
  }
  return find.column_int(0);
}

std::int64_t register_sweep(Database& db, const SweepDefinition& d, const RunContext& context) {
  Transaction transaction(db);
  std::int64_t id = 0;
  if (const std::optional<std::int64_t> existing = find_compatible_sweep(db, d)) {
    id = *existing;
    Statement update = db.prepare(
        "UPDATE sweeps SET status = 'running', host = ?, threads = ?, started_at = ?, updated_at = ?, "
        "spec_text = ?, spec_path = ?, description = ?, owner_pid = ? WHERE id = ?");
    const std::string now = utc_now();
    update.bind(1, context.host).bind(2, context.threads).bind(3, now).bind(4, now);
    update.bind(5, d.spec_text).bind(6, d.spec_path).bind(7, d.description).bind(8, context.process_id).bind(9, id);
    update.run();
  } else {
    Statement insert = db.prepare(
        "INSERT INTO sweeps (name, scenario, family, description, spec_path, spec_text, spec_hash, "
        "base_params, grid, engine_version, total_points, host, threads, created_at, started_at, "
        "updated_at, owner_pid, status) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,'running')");
    const std::string now = utc_now();
    insert.bind(1, d.name).bind(2, d.scenario).bind(3, d.family).bind(4, d.description);
    insert.bind(5, d.spec_path).bind(6, d.spec_text).bind(7, d.spec_hash).bind(8, d.base_params);
    insert.bind(9, d.grid).bind(10, d.engine_version).bind(11, d.total_points);
    insert.bind(12, context.host).bind(13, context.threads).bind(14, now).bind(15, now).bind(16, now);
    insert.bind(17, context.process_id);
    insert.run();
    id = db.last_insert_rowid();
  }
  transaction.commit();
  return id;
}

namespace {

// The stored point indices of a sweep in [first, last] that are congruent to `shard`
// modulo `shard_count`, as SQL over every family's results table (a range of rowids).
std::string stored_in_range_sql(std::int64_t sweep_id, std::int64_t first, std::int64_t last, std::string_view what,
                                std::int64_t shard, std::int64_t shard_count) {
  std::string sql;
  for (Family family : kFamilies) {
    sql += fmt::format("{}SELECT {} FROM {} WHERE row_id BETWEEN {} AND {} AND point_index % {} = {}",
                       sql.empty() ? "" : " UNION ALL ", what, results_table(family), point_row_id(sweep_id, first),
                       point_row_id(sweep_id, last), shard_count, shard);
  }
  return sql;
}

}  // namespace

std::vector<std::int64_t> stored_point_indices(const Database& db, std::int64_t sweep_id, std::int64_t first,
                                               std::int64_t last, std::int64_t shard, std::int64_t shard_count) {
  std::vector<std::int64_t> indices;
  if (first > last) return indices;
  Statement s = db.prepare(stored_in_range_sql(sweep_id, first, last, "point_index", shard, shard_count));
  while (s.step()) indices.push_back(s.column_int(0));
  std::sort(indices.begin(), indices.end());
  return indices;
}

std::int64_t count_stored_points(const Database& db, std::int64_t sweep_id, std::int64_t shard,
                                 std::int64_t shard_count, std::int64_t first, std::int64_t last) {
  if (first > last) return 0;
  return db.scalar_int(fmt::format("SELECT sum(n) FROM ({})",
                                   stored_in_range_sql(sweep_id, first, last, "count(*) AS n", shard, shard_count)));
}

double sweep_elapsed_seconds(const Database& db, std::int64_t sweep_id) {
  Statement s = db.prepare("SELECT elapsed_seconds FROM sweeps WHERE id = ?");
  s.bind(1, sweep_id);
  return s.step() ? s.column_double(0) : 0.0;
}

void end_sweep_run(Database& db, std::int64_t sweep_id, double elapsed_seconds,
                   const std::string& status_if_incomplete) {
  Transaction transaction(db);
  const std::string stored = stored_point_count(sweep_id);
  Statement s = db.prepare(fmt::format(
      "UPDATE sweeps SET elapsed_seconds = ?1, updated_at = ?2, owner_pid = NULL, "
      "status = CASE WHEN {0} >= total_points THEN 'finished' ELSE ?4 END, "
      "finished_at = CASE WHEN {0} >= total_points THEN ?2 ELSE finished_at END WHERE id = ?3",
      stored));
  s.bind(1, elapsed_seconds).bind(2, utc_now()).bind(3, sweep_id).bind(4, status_if_incomplete);
  s.run();
  transaction.commit();
}

std::vector<SweepProgress> sweep_progress(const Database& db) {
  std::string counts;
  for (Family family : kFamilies) {
    counts += fmt::format(
        "{}SELECT sweep_id, sum(status = 'ok') AS ok, sum(status <> 'ok') AS failed, count(reused_from) AS reused "
        "FROM {} GROUP BY sweep_id",
        counts.empty() ? "" : " UNION ALL ", results_table(family));
  }
  Statement s = db.prepare(fmt::format(
      "SELECT s.id, s.name, s.scenario, s.family, s.status, s.host, s.created_at, coalesce(s.updated_at, ''), "
      "coalesce(s.finished_at, ''), s.total_points, coalesce(c.ok, 0), coalesce(c.failed, 0), s.threads, "
      "s.elapsed_seconds, coalesce(s.owner_pid, 0), coalesce(c.reused, 0) FROM sweeps AS s LEFT JOIN ({}) AS c ON c.sweep_id = s.id "
      "ORDER BY s.id",
      counts));
  std::vector<SweepProgress> all;
  while (s.step()) {
    SweepProgress p;
    p.id = s.column_int(0);
    p.name = s.column_text(1);
    p.scenario = s.column_text(2);
    p.family = s.column_text(3);
    p.status = s.column_text(4);
    p.host = s.column_text(5);
    p.created_at = s.column_text(6);
    p.updated_at = s.column_text(7);
    p.finished_at = s.column_text(8);
    p.total = s.column_int(9);
    p.ok = s.column_int(10);
    p.failed = s.column_int(11);
    p.threads = static_cast<int>(s.column_int(12));
    p.elapsed_seconds = s.column_double(13);
    p.owner_pid = s.column_int(14);
    p.reused = s.column_int(15);
    all.push_back(p);
  }
  return all;
}

}  // namespace ctrlsweep::storage
