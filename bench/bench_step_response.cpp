// Transient analysis per order and per k: step response + full stepinfo metrics.
//
// BM_StepResponseAndMetrics analyses a stable all-pole a0/P(s) end to end: roots of P, realisation,
// matrix-exponential ladder, sampled response with horizon extension, and the metric
// events solved exactly between samples. The sampling density is the engine's default,
// the one the accuracy tests (tests/engine/transient/step_metrics_test.cpp) validate against the
// metric tolerances (0.01 percentage points of overshoot, 0.1 % in time).
#include <vector>

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/catalog/transient_scenario.hpp"
#include "engine/design/cdm.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/numerics/balancing.hpp"
#include "engine/transient/frequency_metrics.hpp"
#include "engine/transient/step_metrics.hpp"
#include "engine/transient/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

Polynomial bench_polynomial(int family, int order) {
  switch (family) {
    case 0: return cra_polynomial({.order = order, .alpha = 2.45, .tau = 1.0});
    case 1: return cdm_polynomial({.order = order, .tau = 1.0, .gamma = {}});
    default: {  // Butterworth (maximally flat), unit half-power frequency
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
  for (auto _ : state) benchmark::DoNotOptimize(frequency_metrics(tf));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

void BM_TransientAnalysis(benchmark::State& state) {
  const TransferFunction tf =
      TransferFunction::all_pole(bench_polynomial(static_cast<int>(state.range(0)),
                                                  static_cast<int>(state.range(1))));
  for (auto _ : state) benchmark::DoNotOptimize(analyze_transient(tf));
  state.SetLabel(family_name(static_cast<int>(state.range(0))));
}

// Roots of the order-N CRA polynomial: the engine's Polynomial::roots (balanced companion
// matrix, Francis QR directly on its Hessenberg form, eigenvalues only, sorted) against
// Eigen's general EigenSolver on the same balanced companion matrix (Hessenberg reduction,
// then its real Schur iteration), the path the engine took before. Argument: N.
Eigen::MatrixXd balanced_companion(const Polynomial& p) {
  const int n = p.degree();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) a(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) a(i, n - 1) = -p.coefficient(i) / p.coefficient(n);
  balance_by_powers_of_two(a, static_cast<Eigen::VectorXd*>(nullptr));
  return a;
}

void BM_PolynomialRoots(benchmark::State& state) {
  const Polynomial p = bench_polynomial(0, static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(p.roots());
}

void BM_EigenSolverRoots(benchmark::State& state) {
  const Eigen::MatrixXd a = balanced_companion(bench_polynomial(0, static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, /*computeEigenvectors=*/false);
    benchmark::DoNotOptimize(solver.eigenvalues());
  }
}

// One transient sweep point end to end inside the scenario (design build, poles, step and
// frequency metrics, the row), as the sweep runner calls it: the Butterworth-6 ratio
// k-scaling whose poles spread from one decade (k = 1) to 0.32..752 rad/s (k = 3).
// Argument: 100 k. The cost at k = 3 against k = 1 is the "does not grow with the pole
// spread" ratio; `modal` says which evaluation served (1: partial fractions).
void BM_TransientPoint(benchmark::State& state) {
  const Scenario& scenario = find_scenario("transient");
  const double k = static_cast<double>(state.range(0)) / 100.0;
  // k and k + 0.001 in turn: a sweep's consecutive points differ, and a workspace that
  // kept something of the last point (the modal decomposition of its denominator) would
  // otherwise be timed on repeats of one point.
  std::vector<ParameterSet> points;
  for (const double kk : {k, k + 0.001}) {
    points.push_back(scenario.schema().resolve(
        {{"design", "scaled"}, {"base", "butterworth6"}, {"scaling", "ratio"}, {"k", std::to_string(kk)}}, "transient"));
  }
  const auto workspace = scenario.make_workspace();
  const EvaluateOptions options;
  std::size_t next = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scenario.evaluate(points[next], *workspace, options));
    next = 1 - next;
  }
  const TransientAnalysis a = analyze_transient(TransferFunction::all_pole(
      apply_k_scaling(transient_base_polynomial("butterworth6"), k, KScaling::kRatio)));
  state.counters["samples"] = a.samples;
  state.counters["modal"] = a.path == StepPath::kModal;
}

void orders(benchmark::internal::Benchmark* b) {
  for (int family = 0; family < 3; ++family) {
    for (int order = 2; order <= 10; ++order) b->Args({family, order});
  }
}

BENCHMARK(BM_StepResponseAndMetrics)->Apply(orders)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FrequencyMetrics)->Args({0, 6})->Args({1, 6})->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientAnalysis)->Args({0, 6})->Args({1, 6})->Args({2, 6})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PolynomialRoots)->Arg(4)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_EigenSolverRoots)->Arg(4)->Arg(6)->Arg(10)->Arg(20)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientPoint)->Arg(100)->Arg(150)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ctrlsweep

BENCHMARK_MAIN();
