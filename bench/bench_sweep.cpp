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

// 400 dithered DIDF runs of Example 1 (the default path: the one-period map since engine
// version 11), 1 s horizon each.
const char* kDisturbance = R"(
[sweep]
name = "bench-didf"
scenario = "didf_ex1"
methods = ["didf"]
[grid]
w_d = { linspace = [50.0, 150.0, 400] }
)";

// A transient point against a controller_design point of the same closed-loop order N, as
// whole sweep points (grid, evaluation, row, storage), 5,000 points on one thread:
//   kind 0  transient CRA of order N, tau over [1, 1.3]
//   kind 1  controller_design, output feedback, the all-pole plant 1/(s (s+1) ...) of order
//           (N+1)/2 (N odd), tau over [1, 1.3] (the plant's half of the design reused)
//   kind 2  the same with the plant's gain kp over [1, 1.3]: a new plant at every point
//   kind 3  controller_design, state feedback on an N-state chain of integrators, tau axis
std::string order_spec(int kind, int n) {
  std::string chain = "s";
  for (int i = 1; i < (n + 1) / 2; ++i) chain += "*(s+" + std::to_string(i) + ")";
  std::string ss_a, ss_b, ss_c;
  for (int i = 0; i < n; ++i) {
    std::string row;
    for (int j = 0; j < n; ++j) row += std::string(j == 0 ? "" : ", ") + (j == i + 1 ? "1" : "0");
    ss_a += (i == 0 ? "" : "; ") + row;
    ss_b += std::string(i == 0 ? "" : "; ") + (i == n - 1 ? "1" : "0");
    ss_c += std::string(i == 0 ? "" : ", ") + (i == 0 ? "1" : "0");
  }
  const std::string head = "[sweep]\nname = \"order-point\"\nmethods = [\"cra\"]\n";
  switch (kind) {
    case 0:
      return head + "scenario = \"transient\"\n[fixed]\norder = " + std::to_string(n) +
             "\n[grid]\ntau = { linspace = [1.0, 1.3, 5000] }\n";
    case 1:
      return head + "scenario = \"controller_design\"\n[fixed]\nplant = \"1/(" + chain +
             ")\"\n[grid]\ntau = { linspace = [1.0, 1.3, 5000] }\n";
    case 2:
      return head + "scenario = \"controller_design\"\n[fixed]\nplant = \"kp/(" + chain +
             ")\"\n[grid]\nkp = { linspace = [1.0, 1.3, 5000] }\n";
    default:
      return head + "scenario = \"controller_design\"\n[fixed]\nfeedback = \"state\"\nplant = \"ss([" + ss_a +
             "], [" + ss_b + "], [" + ss_c + "], 0)\"\n[grid]\ntau = { linspace = [1.0, 1.3, 5000] }\n";
  }
}

void run(benchmark::State& state, const std::string& text, long threads, long store) {
  const SweepSpec spec = parse_sweep_spec(text, "bench.toml");
  const std::string path = (std::filesystem::temp_directory_path() / "ctrlsweep_bench_sweep.db").string();
  RunOptions options;
  options.threads = static_cast<int>(threads);
  options.discard_results = store == 0;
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

void run(benchmark::State& state, const char* text) { run(state, text, state.range(0), state.range(1)); }

void BM_SweepTransient(benchmark::State& state) { run(state, kTransient); }
void BM_SweepDidf(benchmark::State& state) { run(state, kDisturbance); }
void BM_SweepButterworthRatio(benchmark::State& state) { run(state, kButterworthRatio); }
// Arguments: the kind above and the order N; one thread, into SQLite. Counters as above
// (us_per_point_eval: the evaluation alone; the time per iteration / 5,000: the whole point).
void BM_SweepOrderPoint(benchmark::State& state) {
  run(state, order_spec(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))), state.range(2),
      state.range(3));
}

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
BENCHMARK(BM_SweepOrderPoint)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (const int n : {3, 5, 7}) {
        for (const int kind : {0, 1, 2}) b->Args({kind, n, 1, 1});
      }
      for (const int n : {4, 6, 8}) {
        for (const int kind : {0, 3}) b->Args({kind, n, 1, 1});
      }
    })
    ->ArgNames({"kind", "order", "threads", "store"})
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
