// A user's models against the papers' presets, one sweep point per iteration through the
// Scenario interface as the sweep runner calls it (workspace reused):
//   BM_PresetPoint / BM_LoopPoint        didf_ex1 against `loop` with its plant and
//                                        controller as text, per method (argument: the
//                                        method's index in kMethods); the loop parses its
//                                        two texts at every point.
//   BM_TransientCraPoint                 a `transient` CRA design of closed-loop order n
//   BM_ControllerDesignPoint             `controller_design`: an output-feedback CRA
//                                        controller for an all-pole plant whose closed loop
//                                        has order n (plant order (n + 1) / 2), with the
//                                        control effort and the loop metrics besides
//   BM_ControllerDesignNewPlantEachPoint the same with the plant's gain changing at every
//                                        point (nothing of the plant's half reused)
//   BM_StateFeedbackPoint                `controller_design` with state feedback on an
//                                        n-state chain of integrators ss(...) plant
// Arguments of the last three: the closed-loop order n. Their points cycle through tau = 1,
// 1.1, 1.2, 1.3, so that no point repeats the one before.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "engine/catalog/scenario_catalog.hpp"

namespace ctrlsweep {
namespace {

using Sets = std::vector<std::pair<std::string, std::string>>;
const char* const kMethods[] = {"none", "didf_averaged", "afc_fixed", "didf", "adaptive_pll"};

// `tau_axis`: the points cycle through four values of the CRA time constant tau (a pure
// time scaling: the same design, the same paths), as a sweep's consecutive points differ
// (a workspace that kept something of the last point would otherwise be timed on repeats
// of one point).
void evaluate_point(benchmark::State& state, const std::string& scenario_name, const Sets& sets,
                    const std::vector<std::string>& model_parameters = {}, bool tau_axis = false) {
  const Scenario& scenario = find_scenario(scenario_name);
  const ParameterSchema schema = scenario.schema().with_model_parameters(model_parameters);
  std::vector<ParameterSet> points;
  for (const char* tau : {"1", "1.1", "1.2", "1.3"}) {
    Sets with_tau = sets;
    if (tau_axis) with_tau.emplace_back("tau", tau);
    points.push_back(schema.resolve(with_tau, scenario_name));
    if (!tau_axis) break;
  }
  const auto workspace = scenario.make_workspace();
  const EvaluateOptions options;
  std::string status;
  std::size_t next = 0;
  for (auto _ : state) {
    PointOutcome out = scenario.evaluate(points[next], *workspace, options);
    next = next + 1 == points.size() ? 0 : next + 1;
    benchmark::DoNotOptimize(out);
    status = out.status;
  }
  state.SetLabel(status);
}

void BM_PresetPoint(benchmark::State& state) {
  evaluate_point(state, "didf_ex1", {{"method", kMethods[state.range(0)]}});
}

void BM_LoopPoint(benchmark::State& state) {
  evaluate_point(state, "loop",
                 {{"method", kMethods[state.range(0)]}, {"w_d", "100"}, {"w0", "100"}, {"horizon", "1"},
                  {"plant", "100/(s+100)"}, {"controller", "1"}});
}

void BM_TransientCraPoint(benchmark::State& state) {
  evaluate_point(state, "transient", {{"design", "cra"}, {"order", std::to_string(state.range(0))}}, {}, true);
}

// 1/(s (s + 1) (s + 2) ...): an all-pole plant of order (n + 1) / 2 (n odd).
std::string chain_plant(int order) {
  std::string den = "s";
  for (int i = 1; i < order; ++i) den += fmt::format("*(s+{})", i);
  return "1/(" + den + ")";
}

void BM_ControllerDesignPoint(benchmark::State& state) {
  const int plant_order = (static_cast<int>(state.range(0)) + 1) / 2;
  evaluate_point(state, "controller_design", {{"design", "cra"}, {"plant", chain_plant(plant_order)}}, {}, true);
}

// The same design where the plant changes at every point (a plant-uncertainty axis: its
// gain kp cycles through 1, 1.1, 1.2, 1.3), so that nothing of the plant's half of the
// design can be reused.
void BM_ControllerDesignNewPlantEachPoint(benchmark::State& state) {
  const int plant_order = (static_cast<int>(state.range(0)) + 1) / 2;
  const std::string plant = "kp" + chain_plant(plant_order).substr(1);  // "kp/(s*(s+1)...)"
  const Scenario& scenario = find_scenario("controller_design");
  const ParameterSchema schema = scenario.schema().with_model_parameters({"kp"});
  std::vector<ParameterSet> points;
  for (const char* kp : {"1", "1.1", "1.2", "1.3"}) {
    points.push_back(schema.resolve({{"design", "cra"}, {"plant", plant}, {"kp", kp}}, "controller_design"));
  }
  const auto workspace = scenario.make_workspace();
  std::size_t next = 0;
  for (auto _ : state) {
    PointOutcome out = scenario.evaluate(points[next], *workspace, EvaluateOptions{});
    next = (next + 1) % points.size();
    benchmark::DoNotOptimize(out);
  }
}

void BM_StateFeedbackPoint(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  // A chain of integrators x_i' = x_{i+1}, u into the last state, y = x_1.
  std::string a, b, c;
  for (int i = 0; i < n; ++i) {
    std::string row;
    for (int j = 0; j < n; ++j) row += fmt::format("{}{}", j == 0 ? "" : ", ", j == i + 1 ? 1 : 0);
    a += (i == 0 ? "" : "; ") + row;
    b += fmt::format("{}{}", i == 0 ? "" : "; ", i == n - 1 ? 1 : 0);
    c += fmt::format("{}{}", i == 0 ? "" : ", ", i == 0 ? 1 : 0);
  }
  evaluate_point(state, "controller_design",
                 {{"design", "cra"}, {"feedback", "state"}, {"plant", fmt::format("ss([{}], [{}], [{}], 0)", a, b, c)}}, {},
                 true);
}

BENCHMARK(BM_PresetPoint)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoopPoint)->DenseRange(0, 4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientCraPoint)->Arg(3)->Arg(5)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControllerDesignPoint)->Arg(3)->Arg(5)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ControllerDesignNewPlantEachPoint)->Arg(3)->Arg(5)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TransientCraPoint)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StateFeedbackPoint)->Arg(4)->Arg(6)->Arg(8)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ctrlsweep

BENCHMARK_MAIN();
