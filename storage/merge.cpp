#include "storage/merge.hpp"

#include <filesystem>

#include <sqlite3.h>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_name.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep::storage {

namespace {

void require_valid_names(const Database& shard, const std::string& path) {
  Statement sweeps = shard.prepare("SELECT id, name FROM sweeps ORDER BY id");
  while (sweeps.step()) {
    const std::string name = sweeps.column_text(1);
    if (!is_valid_sweep_name(name)) {
      throw InputError(fmt::format("merge: sweep {} in {} has the name {:?}, which no spec can give ({})",
                                   sweeps.column_int(0), path, name.substr(0, 80), sweep_name_rule()));
    }
  }
}

void merge_one(Database& out, const std::string& path, MergeSummary& summary) {
  {
    check_mergeable_shard(path);
    if (std::filesystem::equivalent(path, out.path())) {
      throw InputError(fmt::format("merge: '{}' is the output database itself", path));
    }
    Statement attach = out.prepare("ATTACH DATABASE ? AS shard");
    attach.bind(1, sqlite_file_uri(path, "mode=ro"));
    attach.run();
    struct Detach {
      Database& db;
      ~Detach() {
        try {
          db.execute("DETACH DATABASE shard");
        } catch (...) {  // detaching fails only while a statement is open
        }
      }
    } detach{out};
    Transaction transaction(out);
    struct ShardSweep {
      std::int64_t id;
      std::string name, spec_hash, engine_version;
    };
    std::vector<ShardSweep> shard_sweeps;
    {  // read first: DDL on this connection fails while a statement is still reading
      Statement sweeps = out.prepare("SELECT id, name, spec_hash, engine_version FROM shard.sweeps ORDER BY id");
      while (sweeps.step()) {
        shard_sweeps.push_back({sweeps.column_int(0), sweeps.column_text(1), sweeps.column_text(2), sweeps.column_text(3)});
      }
    }
    for (const ShardSweep& shard_sweep : shard_sweeps) {
      const std::int64_t shard_id = shard_sweep.id;
      const std::string& name = shard_sweep.name;
      Statement find = out.prepare("SELECT id, spec_hash, engine_version FROM main.sweeps WHERE name = ?");
      find.bind(1, name);
      std::int64_t id = 0;
      const bool exists = find.step();
      if (exists) {
        id = find.column_int(0);
        const bool same = find.column_text(1) == shard_sweep.spec_hash && find.column_text(2) == shard_sweep.engine_version;
        find.reset();
        if (!same) {
          throw InputError(fmt::format("merge: sweep '{}' in {} has a different grid or engine than in {}", name,
                                       path, out.path()));
        }
      } else {
        Statement copy = out.prepare(
            "INSERT INTO main.sweeps (name, scenario, family, description, spec_path, spec_text, spec_hash, "
            "base_params, grid, engine_version, total_points, host, threads, created_at, started_at, updated_at, "
            "finished_at, elapsed_seconds, status) SELECT name, scenario, family, description, spec_path, "
            "spec_text, spec_hash, base_params, grid, engine_version, total_points, host, threads, created_at, "
            "started_at, updated_at, finished_at, 0, 'incomplete' FROM shard.sweeps WHERE id = ?");
        copy.bind(1, shard_id);
        copy.run();
        id = out.last_insert_rowid();
        ++summary.sweeps_created;
      }
      const std::string results = results_table(
          parse_family(out.scalar_text(fmt::format("SELECT family FROM shard.sweeps WHERE id = {}", shard_id)).value_or("")));
      out.execute("DROP TABLE IF EXISTS temp.new_points");
      Statement fresh = out.prepare(fmt::format(
          "CREATE TEMP TABLE new_points AS SELECT point_index FROM shard.{0} AS s WHERE {1} "
          "AND NOT EXISTS (SELECT 1 FROM main.{0} AS m WHERE m.row_id = ?1 * {2} + s.point_index)",
          results, sweep_rows(shard_id, "s"), kPointsPerSweep));
      fresh.bind(1, id);
      fresh.run();
      const long long added = out.scalar_int("SELECT count(*) FROM temp.new_points");
      const long long offered =
          out.scalar_int(fmt::format("SELECT count(*) FROM shard.{} WHERE {}", results, sweep_rows(shard_id)));
      // Every column of the family's results table but sweep_id, in table order.
      std::string columns;
      for (const std::string& column : table_columns(out, results, {"sweep_id", "row_id"})) {
        columns += fmt::format(", \"{}\"", column);
      }
      const std::string selection = "point_index IN (SELECT point_index FROM temp.new_points)";
      {  // results rows get their rowid in the output's sweep id
        Statement insert = out.prepare(fmt::format(
            "INSERT INTO main.{0} (row_id, sweep_id{1}) SELECT ?1 * {2} + point_index, ?1{1} FROM shard.{0} "
            "WHERE {3} AND {4}",
            results, columns, kPointsPerSweep, sweep_rows(shard_id), selection));
        insert.bind(1, id);
        insert.run();
      }
      {
        Statement insert = out.prepare(fmt::format(
            "INSERT INTO main.traces (sweep_id, point_index, signal, sample, t, value) SELECT ?1, point_index, "
            "signal, sample, t, value FROM shard.traces WHERE sweep_id = ?2 AND {}",
            selection));
        insert.bind(1, id).bind(2, shard_id);
        insert.run();
      }
      out.execute("DROP TABLE temp.new_points");
      Statement status = out.prepare(fmt::format(
          "UPDATE main.sweeps SET elapsed_seconds = elapsed_seconds + CASE WHEN ?4 > 0 THEN (SELECT "
          "elapsed_seconds FROM shard.sweeps WHERE id = ?2) ELSE 0 END, updated_at = ?3, status = CASE WHEN {0} "
          ">= total_points THEN 'finished' ELSE 'incomplete' END, finished_at = CASE WHEN {0} >= total_points "
          "THEN ?3 ELSE NULL END WHERE id = ?1",
          stored_point_count(id, "main")));
      status.bind(1, id).bind(2, shard_id).bind(3, utc_now()).bind(4, static_cast<std::int64_t>(added));
      status.run();
      summary.points_added += added;
      summary.points_already_present += offered - added;
    }
    transaction.commit();
  }
}

}  // namespace

void check_mergeable_shard(const std::string& shard_path) {
  // The file is ours (current schema, nothing added), and every name in it is one a spec
  // could give: names become file names and figure text wherever the merged file goes.
  std::error_code ec;
  if (!std::filesystem::exists(shard_path, ec)) throw InputError(fmt::format("merge: shard '{}': no such file", shard_path));
  const Database shard = open_results_database_readonly(shard_path);
  require_valid_names(shard, shard_path);
}

MergeSummary merge_databases(Database& out, const std::vector<std::string>& shard_paths,
                             const std::atomic<bool>* stop) {
  MergeSummary summary;
  // SQLite calls this every few thousand virtual-machine steps; non-zero interrupts the
  // statement, and the shard's transaction rolls back.
  const auto stop_requested = [](void* flag) {
    return static_cast<const std::atomic<bool>*>(flag)->load(std::memory_order_relaxed) ? 1 : 0;
  };
  if (stop != nullptr) sqlite3_progress_handler(out.handle(), 1000, stop_requested, const_cast<std::atomic<bool>*>(stop));
  struct ClearHandler {
    sqlite3* db;
    ~ClearHandler() { sqlite3_progress_handler(db, 0, nullptr, nullptr); }
  } clear_handler{out.handle()};
  std::size_t merged = 0;
  for (const std::string& path : shard_paths) {
    if (stop != nullptr && stop->load()) {
      throw MergeInterrupted(fmt::format("merge interrupted: {} of {} shard(s) merged", merged, shard_paths.size()));
    }
    try {
      merge_one(out, path, summary);
    } catch (const StorageError& e) {
      if ((e.code() & 0xff) == SQLITE_INTERRUPT) {
        throw MergeInterrupted(fmt::format("merge interrupted: {} of {} shard(s) merged, {} rolled back", merged,
                                           shard_paths.size(), path));
      }
      throw;
    }
    ++merged;
  }
  return summary;
}

}  // namespace ctrlsweep::storage
