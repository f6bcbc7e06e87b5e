// SQLite insert throughput of the ResultWriter: points of the transient family
// (the widest rows a fast sweep produces), evaluated once and then written again and
// again into a fresh database file per iteration, so the number is storage alone.
// Reports points per second and the writer thread's CPU time per point, beside
// BM_RawInsertFloor: the same rows (same table, same values) written by one thread with
// one raw sqlite3 prepared statement in 4096-row transactions, nothing else: SQLite's own
// floor for this row on this machine.
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>

#include <fmt/format.h>
#include <sqlite3.h>

#include "bench/sample_points.hpp"
#include "engine/catalog/scenario_catalog.hpp"
#include "storage/result_writer.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "storage/thread_cpu_time.hpp"

namespace ctrlsweep::storage {
namespace {

std::vector<StoredPoint> sample_points(int count) { return transient_sample_points(count); }

void BM_ResultWriter(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const std::vector<StoredPoint> points = sample_points(count);
  const std::string path = (std::filesystem::temp_directory_path() / "ctrlsweep_bench_storage.db").string();
  double cpu = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
    Database db = open_results_database(path);
    SweepDefinition d{"bench", "transient", "transient", "", "", "", "h", "{}", "{}", "1", count};
    const std::int64_t id = register_sweep(db, d, {"host", 1, 0});
    std::vector<StoredPoint> copy = points;
    state.ResumeTiming();
    ResultWriter writer(std::move(db), id, Family::kTransient, find_scenario("transient").result_columns(), {});
    for (std::size_t i = 0; i < copy.size(); i += 64) {
      std::vector<StoredPoint> batch(std::make_move_iterator(copy.begin() + static_cast<long>(i)),
                                     std::make_move_iterator(copy.begin() + static_cast<long>(std::min(i + 64, copy.size()))));
      writer.push(std::move(batch));
    }
    const ResultWriterSummary s = writer.close();
    cpu += s.storage_cpu_seconds;
  }
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["writer_cpu_us_per_point"] = 1e6 * cpu / static_cast<double>(state.iterations() * count);
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}


void BM_RawInsertFloor(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const std::vector<StoredPoint> points = sample_points(count);
  const std::vector<ResultColumn>& columns = find_scenario("transient").result_columns();
  const std::string path = (std::filesystem::temp_directory_path() / "ctrlsweep_bench_storage_raw.db").string();
  std::string names = "row_id, sweep_id, point_index, point_key, point_method, params, status, message, steps, "
                      "rhs_evaluations, wall_seconds";
  std::string values = "?,?,?,?,?,?,?,?,?,?,?";
  for (const ResultColumn& c : columns) {
    names += fmt::format(", \"{}\"", c.name);
    values += ",?";
  }
  const std::string sql = fmt::format("INSERT INTO results_transient ({}) VALUES ({})", names, values);
  double cpu = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
    std::int64_t id = 0;
    {
      Database db = open_results_database(path);  // the schema, WAL, synchronous = NORMAL
      SweepDefinition d{"bench", "transient", "transient", "", "", "", "h", "{}", "{}", "1", count};
      id = register_sweep(db, d, {"host", 1, 0});
    }
    sqlite3* raw = nullptr;
    sqlite3_open(path.c_str(), &raw);
    sqlite3_exec(raw, "PRAGMA synchronous = NORMAL", nullptr, nullptr, nullptr);
    sqlite3_stmt* insert = nullptr;
    sqlite3_prepare_v3(raw, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &insert, nullptr);
    state.ResumeTiming();
    const double start = thread_cpu_seconds();
    for (int i = 0; i < count; ++i) {
      if (i % 4096 == 0) sqlite3_exec(raw, i == 0 ? "BEGIN IMMEDIATE" : "COMMIT; BEGIN IMMEDIATE", nullptr, nullptr, nullptr);
      const StoredPoint& p = points[static_cast<std::size_t>(i)];
      sqlite3_bind_int64(insert, 1, point_row_id(id, p.index));
      sqlite3_bind_int64(insert, 2, id);
      sqlite3_bind_int64(insert, 3, p.index);
      sqlite3_bind_text(insert, 4, p.key.data(), static_cast<int>(p.key.size()), SQLITE_STATIC);
      sqlite3_bind_text(insert, 5, p.method.data(), static_cast<int>(p.method.size()), SQLITE_STATIC);
      sqlite3_bind_text(insert, 6, p.params_json.data(), static_cast<int>(p.params_json.size()), SQLITE_STATIC);
      sqlite3_bind_text(insert, 7, p.outcome.status.data(), static_cast<int>(p.outcome.status.size()), SQLITE_STATIC);
      sqlite3_bind_null(insert, 8);
      sqlite3_bind_int64(insert, 9, 0);
      sqlite3_bind_int64(insert, 10, 0);
      sqlite3_bind_double(insert, 11, 0.0);
      int index = 12;
      for (const Cell& cell : p.outcome.cells) {
        std::visit(
            [&](const auto& v) {
              using T = std::decay_t<decltype(v)>;
              if constexpr (std::is_same_v<T, std::monostate>) sqlite3_bind_null(insert, index);
              else if constexpr (std::is_same_v<T, long long>) sqlite3_bind_int64(insert, index, v);
              else if constexpr (std::is_same_v<T, std::string>) {
                sqlite3_bind_text(insert, index, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
              } else sqlite3_bind_double(insert, index, v);
            },
            cell);
        ++index;
      }
      const int rc = sqlite3_step(insert);
      sqlite3_reset(insert);
      if (rc != SQLITE_DONE) {
        state.SkipWithError(sqlite3_errmsg(raw));
        break;
      }
    }
    sqlite3_exec(raw, "COMMIT", nullptr, nullptr, nullptr);
    cpu += thread_cpu_seconds() - start;
    sqlite3_finalize(insert);
    sqlite3_close(raw);
  }
  state.SetItemsProcessed(state.iterations() * count);
  state.counters["writer_cpu_us_per_point"] = 1e6 * cpu / static_cast<double>(state.iterations() * count);
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}

BENCHMARK(BM_ResultWriter)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RawInsertFloor)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ctrlsweep::storage

BENCHMARK_MAIN();
