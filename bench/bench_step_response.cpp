// Exact-ZOH step response + full stepinfo metrics, per order (SPEC 9, issue: foundation).
//
// Each benchmark analyses a stable all-pole a0/P(s) end to end: roots of P, realisation,
// matrix-exponential ladder, sampled response with horizon extension, and the metric
// events solved exactly between samples. The sampling density is the engine's default,
// the one the accuracy tests (tests/engine/step_metrics_test.cpp) validate against the
// SPEC 3.4 tolerances.
#include <benchmark/benchmark.h>

#include "engine/cdm.hpp"
#include "engine/cra.hpp"
#include "engine/frequency_metrics.hpp"
#include "engine/step_metrics.hpp"
#include "engine/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

Polynomial bench_polynomial(int family, int order) {
  switch (family) {
    case 0: return cra_polynomial({.order = order, .alpha = 2.45, .tau = 1.0});
    case 1: return cdm_polynomial({.order = order, .tau = 1.0, .gamma = {}});
    default: {  // Butterworth (maximally flat), unit bandwidth
      std::vector<std::complex<double>> poles;
      for (int k = 0; k < order; ++k) {
        poles.push_back(std::polar(1.0, 3.14159265358979323846 * (2 * k + order + 1) / (2.0 * order)));
      }
      return Polynomial::from_roots(poles);
    }
  }
}

const char* family_name(int family) {
  return family == 0 ? "cra" : family == 1 ? "cdm" : "butterworth";
}

void BM_StepResponseAndMetrics(benchmark::State& state) {
  const int family = static_cast<int>(state.range(0));
  const int order = static_cast<int>(state.range(1));
  const TransferFunction tf = TransferFunction::all_pole(bench_polynomial(family, order));
  int samples = 0;
  for (auto _ : state) {
    const StepResponse response = simulate_step(tf);
    const StepMetrics metrics = step_metrics(response);
    benchmark::DoNotOptimize(metrics);
    samples = response.samples();
  }
  state.counters["samples"] = samples;
  state.SetLabel(family_name(family));
}

void BM_FrequencyMetrics(benchmark::State& state) {
  const TransferFunction tf =
      TransferFunction::all_pole(bench_polynomial(static_cast<int>(state.range(0)),
                                                  static_cast<int>(state.range(1))));
  const auto poles = tf.poles();
  for (auto _ : state) benchmark::DoNotOptimize(frequency_metrics(tf, poles));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

void BM_TransientAnalysis(benchmark::State& state) {
  const TransferFunction tf =
      TransferFunction::all_pole(bench_polynomial(static_cast<int>(state.range(0)),
                                                  static_cast<int>(state.range(1))));
  for (auto _ : state) benchmark::DoNotOptimize(analyze_transient(tf));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

void orders(benchmark::internal::Benchmark* b) {
  for (int family = 0; family < 3; ++family) {
    for (int order = 2; order <= 10; ++order) b->Args({family, order});
  }
}

BENCHMARK(BM_StepResponseAndMetrics)->Apply(orders)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrequencyMetrics)->Args({0, 6})->Args({1, 6})->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientAnalysis)->Args({0, 6})->Args({1, 6})->Args({2, 6})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ctrlsweep

BENCHMARK_MAIN();
