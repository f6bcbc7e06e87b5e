// Sweep throughput against the thread count: a whole `ctrlsweep run` — grid
// expansion, evaluation on OpenMP threads, the single SQLite writer — into a fresh file
// per iteration. Arguments: threads, store (1: into SQLite; 0: results discarded, the
// same sweep without storage). Counters: points per second, the writer thread's CPU
// time as a share of the wall time, and the mean evaluation time of one point.
// Parallel efficiency at N threads = rate(N) / (N rate(1)); what storage adds to the
// wall time = time(store 1) / time(store 0) - 1.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "sweeps/sweep_runner.hpp"

namespace ctrlsweep {
namespace {

// 20,000 CRA designs (order x alpha x tau x k), each an exact step response with metrics.
const char* kTransient = R"(
[sweep]
name = "bench-cra"
scenario = "transient"
methods = ["cra"]
[grid]
order = [4, 5, 6, 7, 8]
alpha = { linspace = [1.8, 3.0, 40] }
tau = { logspace = [-1.0, 1.0, 10] }
k = { linspace = [0.8, 1.25, 10] }
)";

// The Butterworth-6 ratio k-scaling over k = 1..3 (poles spread to 0.32..752 rad/s),
// 20,000 points: the transient family's cost that does not grow with the spread.
const char* kButterworthRatio = R"(
[sweep]
name = "bench-butterworth-ratio"
scenario = "transient"
methods = ["scaled"]
[fixed]
base = "butterworth6"
scaling = "ratio"
[grid]
k = { linspace = [1.0, 3.0, 20000] }
)";

// 400 dithered DIDF runs of Example 1 (the default dopri5 integrator), 1 s horizon each.
const char* kDisturbance = R"(
[sweep]
name = "bench-didf"
scenario = "didf_ex1"
methods = ["didf"]
[grid]
w_d = { linspace = [50.0, 150.0, 400] }
)";

void run(benchmark::State& state, const char* text) {
  const SweepSpec spec = parse_sweep_spec(text, "bench.toml");
  const std::string path = (std::filesystem::temp_directory_path() / "ctrlsweep_bench_sweep.db").string();
  RunOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.discard_results = state.range(1) == 0;
  double points = 0, storage_cpu = 0, wall = 0, evaluate = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
    state.ResumeTiming();
    const RunSummary s = run_sweep(spec, path, options);
    points += static_cast<double>(s.computed);
    storage_cpu += s.storage_cpu_seconds;
    wall += s.wall_seconds;
    evaluate += s.evaluate_seconds;
  }
  state.counters["points_per_s"] = benchmark::Counter(points, benchmark::Counter::kIsRate);
  state.counters["storage_cpu_share"] = wall > 0 ? storage_cpu / wall : 0.0;
  state.counters["us_per_point_eval"] = 1e6 * evaluate / points;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
}

void BM_SweepTransient(benchmark::State& state) { run(state, kTransient); }
void BM_SweepDidf(benchmark::State& state) { run(state, kDisturbance); }
void BM_SweepButterworthRatio(benchmark::State& state) { run(state, kButterworthRatio); }

BENCHMARK(BM_SweepTransient)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "store"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_SweepButterworthRatio)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "store"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_SweepDidf)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "store"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace ctrlsweep

BENCHMARK_MAIN();
