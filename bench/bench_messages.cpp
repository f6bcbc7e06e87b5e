// What rank 0 of an MPI run pays per point it receives, beside what the writer pays to
// store it (bench_storage): decoding a Results message of 4096 points (transient: the
// widest rows of a fast sweep; didf_ex1: a disturbance run), and what a worker pays to
// encode it. With the writer's CPU per point these give the points per second one
// writer rank can take in (README, "Beyond one machine").
#include <benchmark/benchmark.h>

#include "bench/sample_points.hpp"
#include "sweeps/distributed/messages.hpp"

namespace ctrlsweep::distributed {
namespace {

std::vector<storage::StoredPoint> family_points(int family, int count) {
  if (family == 0) return transient_sample_points(count);
  return sample_points("didf_ex1", count, {{"method", "didf"}, {"w_d", "80"}}, "didf", R"({"method":"didf","w_d":80})");
}

void BM_EncodeResults(benchmark::State& state) {
  Results results{false, family_points(static_cast<int>(state.range(0)), 4096)};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::byte> message = encode(results);
    bytes = message.size();
    benchmark::DoNotOptimize(message.data());
  }
  state.SetItemsProcessed(state.iterations() * 4096);
  state.counters["bytes_per_point"] = static_cast<double>(bytes) / 4096.0;
}

void BM_DecodeResults(benchmark::State& state) {
  const std::vector<std::byte> message = encode(Results{false, family_points(static_cast<int>(state.range(0)), 4096)});
  for (auto _ : state) {
    Results results = decode_results(message);
    benchmark::DoNotOptimize(results.points.data());
  }
  state.SetItemsProcessed(state.iterations() * 4096);
}

// Argument: 0 transient, 1 didf_ex1.
BENCHMARK(BM_EncodeResults)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DecodeResults)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ctrlsweep::distributed

BENCHMARK_MAIN();
