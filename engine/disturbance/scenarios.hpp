#pragma once
// The disturbance-cancellation scenarios, with their full parameter schema (the names
// used by `--set key=value` and sweep specs):
//   loop      a user's loop: `plant` G and `controller` K as model expressions
//             (engine/models/model_expression.hpp) whose names that are not scenario
//             parameters are model parameters, given like any other; w_d and horizon
//             have no default, w0 defaults to w_d.
// and the DIDF paper's Examples 1 and 2, presets of `loop` (the same code with the
// plant and controller fixed):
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
#include "engine/models/model_expression.hpp"
#include "engine/scenario/parameter_schema.hpp"

namespace ctrlsweep::disturbance {

struct DisturbanceScenario {
  std::string name;
  std::string description;
  ParameterSchema schema;
  // A preset's plant and controller; empty for `loop`, whose `plant` and `controller`
  // parameters hold them.
  std::string plant, controller;
};

// The scenario table (immutable).
const std::vector<DisturbanceScenario>& disturbance_scenarios();
const DisturbanceScenario& find_disturbance_scenario(const std::string& name);  // InputError

struct ScenarioRun {
  Experiment experiment;
  SimulationOptions options;
  std::optional<DidfCoefficients> design;  // when the DIDF coefficients were designed
};

// A model text of a point, parsed, with every name it uses checked to be a numeric
// parameter of the point's schema with a value (the spec parser adds the model
// parameters); evaluate it with `values.number`. Throws InputError naming the expression.
ModelExpression point_model(const std::string& text, std::string_view label, const ParameterSet& values);
// The check point_model makes on a parsed text (for callers that keep the parse).
void check_model_names(const ModelExpression& model, const ParameterSet& values);
// point_model(...) evaluated to a transfer function.
TransferFunction point_transfer_function(const std::string& text, std::string_view label, const ParameterSet& values);

// The plant and controller texts of a point: the preset's, or the `plant` and
// `controller` parameters of `loop`.
std::pair<std::string, std::string> loop_texts(const DisturbanceScenario& scenario, const ParameterSet& values);

// The loop of a point: the model texts evaluated with the point's values (scenario and
// model parameters). Throws InputError naming the expression for an unknown name, a
// zero or non-finite denominator, an improper model or an algebraic loop.
FeedbackLoop scenario_loop(const DisturbanceScenario& scenario, const ParameterSet& values);
// A preset's loop by name (kc is used by didf_ex2 only).
FeedbackLoop scenario_loop(const std::string& scenario, double kc);

// Builds one run from resolved parameters. Throws InputError for inconsistent values
// (e.g. design = manual without kp and kq).
ScenarioRun build_scenario_run(const DisturbanceScenario& scenario, const ParameterSet& values);

}  // namespace ctrlsweep::disturbance
