#pragma once
// The disturbance-cancellation scenarios of the DIDF paper (Examples 1 and 2), with
// their full parameter schema (the names used by `--set key=value` and sweep specs).
//   didf_ex1  G = 100/(s+100), K = 1, r = 0, A_d = 1, w0 = w_d = 100 rad/s, horizon 1 s
//   didf_ex2  G = 50/(s(s^2+15s+50)), K = kc (s+3.5)/(s+2.5), A_d = 2, w0 = w_d = pi,
//             horizon 30 s. The paper prints kc = 50, for which the nominal loop is
//             unstable (poles 2.466 +- 11.205j; stable only for kc < ~11): that value is
//             reported as unstable_nominal. The default kc = 5 is this project's
//             assumption, chosen stable.

#include <optional>
#include <string>
#include <vector>

#include "engine/disturbance/closed_loop_model.hpp"
#include "engine/disturbance/simulation.hpp"
#include "engine/scenario/parameter_schema.hpp"

namespace ctrlsweep::disturbance {

struct DisturbanceScenario {
  std::string name;
  std::string description;
  ParameterSchema schema;
};

// The scenario table (immutable).
const std::vector<DisturbanceScenario>& disturbance_scenarios();
const DisturbanceScenario& find_disturbance_scenario(const std::string& name);  // InputError

struct ScenarioRun {
  Experiment experiment;
  SimulationOptions options;
  std::optional<DidfCoefficients> design;  // when the DIDF coefficients were designed
};

// The loop of a scenario (kc is used by didf_ex2 only).
FeedbackLoop scenario_loop(const std::string& scenario, double kc);

// Builds one run from resolved parameters. Throws InputError for inconsistent values
// (e.g. design = manual without kp and kq).
ScenarioRun build_scenario_run(const DisturbanceScenario& scenario, const ParameterSet& values);

}  // namespace ctrlsweep::disturbance
