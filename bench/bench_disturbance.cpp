// Disturbance-cancellation runs: one didf_ex1 run per iteration, reusing the
// per-thread SolverWorkspace as a sweep does. Integrator 0 = CVODE Adams, 1 = CVODE BDF,
// 2 = ARKODE ERK (Dormand-Prince 5(4); measured faster here than Verner 8(5)6 and
// Fehlberg 7(8)), 3 = exact (the linear loops: none, didf_averaged and the two AFCs
// exactly discretised, the dithered didf by its one-period map; the default for them since
// engine version 11), 4 = dopri5 (the engine's own Dormand-Prince 5(4), the default for the
// nonlinear loops). The scenario's default rtol (1e-6; 1e-7 for adaptive_indirect since
// engine version 8), 1 s horizon.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "engine/disturbance/dormand_prince.hpp"
#include "engine/disturbance/run_recorder.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep::disturbance {
namespace {

const char* kIntegrators[] = {"adams", "bdf", "erk", "exact", "dopri5"};

void run_scenario(benchmark::State& state, std::vector<std::pair<std::string, std::string>> sets,
                  const char* integrator = nullptr) {
  if (integrator == nullptr) integrator = kIntegrators[state.range(0)];
  sets.emplace_back("integrator", integrator);
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  const ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve(sets, scenario.name));
  const ClosedLoopModel model(run.experiment);
  SolverWorkspace workspace;
  long steps = 0;
  double residual = 0.0;
  for (auto _ : state) {
    const SimulationResult result = workspace.run(model, run.options);
    // DoNotOptimize on a const object: its read-write form can clobber a double in 1.7.
    benchmark::DoNotOptimize(result);
    steps = result.stats.steps;
    residual = result.metrics.residual_amplitude;
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["residual"] = residual;
  state.SetLabel(integrator);
}

void BM_DidfDithered(benchmark::State& state) { run_scenario(state, {{"method", "didf"}}); }
// The dithered run at the disturbance frequency w_d = the argument (rad/s), by the
// default path (the one-period map) and by dopri5: the peer comparison's three problems
// (bench/peer/scipy_didf.py).
void BM_DidfDitheredAt(benchmark::State& state) {
  const std::string w_d = std::to_string(state.range(0));
  run_scenario(state, {{"method", "didf"}, {"w_d", w_d}}, "auto");
}
void BM_DidfDitheredDopri5At(benchmark::State& state) {
  const std::string w_d = std::to_string(state.range(0));
  run_scenario(state, {{"method", "didf"}, {"w_d", w_d}}, "dopri5");
}
// The alternative to the one-period map's Taylor build: Phi(T) alone by integrating the
// variational equation Phi' = M(t) Phi over one dither period with dopri5 at rtol 1e-12
// (n^2 states), on didf_ex1's loop. It gives Phi(T) only; the one-period map also needs
// the signals inside the period, which dopri5's order-4 dense output does not give to
// 1e-12.
void BM_DidfPeriodMapByIntegration(benchmark::State& state) {
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  const ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve({{"method", "didf"}}, "didf_ex1"));
  const ClosedLoopModel model(run.experiment);
  const LinearForm form = detail::balanced(model.linear_form());
  const int n = static_cast<int>(form.m.rows());
  const double period = 2.0 * std::numbers::pi / form.periodic_frequency;
  const OdeFunction variational{[](const void* context, double t, const double* x, double* dx) {
                                  const LinearForm& f = *static_cast<const LinearForm*>(context);
                                  const auto size = f.m.rows();
                                  const double q = std::cos(f.periodic_frequency * t + f.periodic_phase);
                                  const Eigen::Map<const Eigen::MatrixXd> phi(x, size, size);
                                  Eigen::Map<Eigen::MatrixXd> derivative(dx, size, size);
                                  derivative.noalias() = f.m * phi;
                                  derivative.noalias() += (q * f.periodic_column) * (f.periodic_u * phi);
                                },
                                &form};
  std::vector<double> identity(static_cast<std::size_t>(n * n), 0.0), phi(identity.size());
  for (int i = 0; i < n; ++i) identity[static_cast<std::size_t>(i * n + i)] = 1.0;
  DormandPrinceOptions options;
  options.rtol = 1e-12;
  options.atol.assign(identity.size(), 1e-14);
  options.end_time = period;
  DormandPrince54 integrator;
  for (auto _ : state) {
    integrator.reset(variational, 0.0, identity, options);
    integrator.evaluate(period, phi.data());
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["steps"] = static_cast<double>(integrator.steps());
}
void BM_AfcFixed(benchmark::State& state) { run_scenario(state, {{"method", "afc_fixed"}}); }
void BM_AfcKnown(benchmark::State& state) { run_scenario(state, {{"method", "afc_known"}}); }
void BM_DidfAveraged(benchmark::State& state) { run_scenario(state, {{"method", "didf_averaged"}}); }
void BM_AdaptivePll(benchmark::State& state) { run_scenario(state, {{"method", "adaptive_pll"}}); }
void BM_AdaptiveIndirect(benchmark::State& state) { run_scenario(state, {{"method", "adaptive_indirect"}}); }

BENCHMARK(BM_DidfDithered)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DidfDitheredAt)->Arg(50)->Arg(100)->Arg(150)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DidfDitheredDopri5At)->Arg(50)->Arg(100)->Arg(150)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DidfPeriodMapByIntegration)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AfcFixed)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AfcKnown)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DidfAveraged)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdaptivePll)->DenseRange(0, 2)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AdaptiveIndirect)->DenseRange(0, 2)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ctrlsweep::disturbance

BENCHMARK_MAIN();
