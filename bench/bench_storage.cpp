// SQLite insert throughput of the ResultWriter (SPEC 9): points of the transient family
// (the widest rows a fast sweep produces), evaluated once and then written again and
// again into a fresh database file per iteration, so the number is storage alone.
// Reports points per second and the writer thread's CPU time per point.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "engine/scenario.hpp"
#include "storage/result_writer.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep::storage {
namespace {

std::vector<StoredPoint> sample_points(int count) {
  const Scenario& scenario = find_scenario("transient");
  const auto workspace = scenario.make_workspace();
  ParameterSet values = scenario.schema().defaults();
  values.assign(scenario.schema().parse("order", "6", "transient"));
  const PointOutcome outcome = scenario.evaluate(values, *workspace, {});
  std::vector<StoredPoint> points(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    StoredPoint& p = points[static_cast<std::size_t>(i)];
    p.index = i;
    p.key = "0123456789abcdef0123456789abcdef";
    p.method = "cra";
    p.params_json = R"({"design":"cra","order":6,"alpha":2.3454545454545452,"tau":0.42813323987193935,"k":1.05})";
    p.outcome = outcome;
  }
  return points;
}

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
    const std::int64_t id = register_sweep(db, d, {"host", 1});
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

BENCHMARK(BM_ResultWriter)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ctrlsweep::storage

BENCHMARK_MAIN();
