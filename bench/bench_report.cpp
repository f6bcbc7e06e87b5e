// Report generation (the goal: a report of a 100k-point sweep in under 30 s): the shipped
// sweeps/specs/cra_100k.toml is run once into a temporary database (not timed), then
// each iteration writes the whole report — CSV of every point, figures through gnuplot,
// findings, HTML and Markdown — into a fresh directory.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "reports/report_writer.hpp"
#include "sweeps/sweep_runner.hpp"

namespace ctrlsweep {
namespace {

namespace fs = std::filesystem;

const std::string& database() {
  static const std::string path = [] {
    const std::string db = (fs::temp_directory_path() / "ctrlsweep_bench_report.db").string();
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(db + ext);
    run_sweep(load_sweep_spec(std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/specs/cra_100k.toml"), db, RunOptions{});
    return db;
  }();
  return path;
}

void BM_Report100k(benchmark::State& state) {
  const std::string db = database();
  const fs::path out = fs::temp_directory_path() / "ctrlsweep_bench_report";
  reports::ReportOptions options;
  options.database = db;
  options.directory = out.string();
  int figures = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(out);
    state.ResumeTiming();
    const reports::ReportSummary s = reports::write_report(options);
    figures = s.figures;
  }
  state.counters["figures"] = figures;
  fs::remove_all(out);
}

BENCHMARK(BM_Report100k)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace ctrlsweep

BENCHMARK_MAIN();
