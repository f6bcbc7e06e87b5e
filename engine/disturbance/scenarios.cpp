#include "engine/disturbance/scenarios.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "engine/models/model_expression.hpp"

namespace ctrlsweep::disturbance {
namespace {

using Kind = ParameterSpec::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDerived = std::numeric_limits<double>::quiet_NaN();

ParameterSpec real(std::string name, double value, std::string unit, double min, bool exclusive,
                   std::string description, std::string derived = "") {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = Kind::kReal;
  s.default_value = value;
  s.default_text = std::move(derived);
  s.unit = std::move(unit);
  s.min = min;
  s.min_exclusive = exclusive;
  s.description = std::move(description);
  return s;
}

ParameterSpec bounded(ParameterSpec spec, double max, Kind kind = Kind::kReal) {
  spec.max = max;
  spec.kind = kind;
  return spec;
}

ParameterSpec expression(std::string name, std::string default_text, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = Kind::kExpression;
  s.default_text = std::move(default_text);
  s.description = std::move(description);
  return s;
}

ParameterSpec choice(std::string name, std::vector<std::string> choices, std::string description) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = Kind::kChoice;
  s.default_text = choices.front();
  s.choices = std::move(choices);
  s.description = std::move(description);
  return s;
}

// The integrators' default relative tolerance, and the indirect method's (see build_scenario_run).
constexpr double kDefaultRtol = 1e-6;
constexpr double kIndirectRtol = 1e-7;

// Far above any loop of these scenarios, low enough that nothing derived from them
// overflows; what a run would cost (its samples) is checked per point.
constexpr double kMaxFrequency = 1e6;  // rad/s
constexpr double kMaxHorizon = 1e6;    // s

// A user's loop (w and horizon NaN) has no natural frequency or length: w_d and horizon
// are then required and w0 defaults to w_d.
std::vector<ParameterSpec> common_parameters(double w, double amplitude, double horizon) {
  std::vector<std::string> methods;
  for (Method m : kAllMethods) methods.emplace_back(to_string(m));
  const bool user_loop = std::isnan(w);
  std::vector<ParameterSpec> p = {
      choice("method", methods, "cancellation method under test"),
      bounded(real("w_d", w, "rad/s", 0.0, true, "disturbance frequency (initial value for non-constant profiles)",
                   user_loop ? "required" : ""),
              kMaxFrequency),
      bounded(real("w0", w, "rad/s", 0.0, true, "design frequency of DIDF and the adaptive methods",
                   user_loop ? "= w_d" : ""),
              kMaxFrequency),
      real("A_d", amplitude, "", 0.0, false, "disturbance amplitude"),
      real("phi_d", 0.0, "rad", -kInf, false, "disturbance initial phase"),
      choice("profile", {"constant", "step", "drift", "fm"}, "disturbance frequency profile"),
      bounded(real("w_d2", kDerived, "rad/s", 0.0, true, "step profile: frequency after t_s", "= w_d"), kMaxFrequency),
      real("t_s", kDerived, "s", 0.0, false, "step profile: switching time", "= horizon / 2"),
      real("drift_rate", 0.0, "rad/s^2", -kInf, false, "drift profile: dw_d/dt"),
      real("dw", 0.0, "rad/s", 0.0, false, "fm profile: frequency deviation"),
      bounded(real("w_m", 1.0, "rad/s", 0.0, true, "fm profile: modulation frequency"), kMaxFrequency),
      real("r", 0.0, "", -kInf, false, "step reference amplitude (0 = none)"),
      choice("design", {"math", "nyquist", "manual"}, "DIDF coefficient design"),
      real("kp", kDerived, "", -kInf, false, "DIDF real coefficient (design = manual)", "designed"),
      real("kq", kDerived, "", -kInf, false, "DIDF imaginary coefficient (design = manual)", "designed"),
      real("l", 1.0, "", 0.0, true, "DIDF dither amplitude (changes no result unless design = manual)"),
      choice("injection", {"subtract", "add"}, "DIDF injection: u = v + d - u_d or + u_d"),
      choice("shifter", {"allpass", "derivative"}, "DIDF 90-degree phase shifter H"),
      real("rho", 10.0 * std::numbers::pi, "", 0.0, true, "dither ratio w2 / w0"),
      real("theta2", 0.0, "rad", -kInf, false, "dither phase"),
      real("tau_a", kDerived, "s", 0.0, true, "adaptation time constant", "2 periods of w0"),
      real("g", kDerived, "", 0.0, false, "AFC gain", "2 / (tau_a |P(j w0)|^2)"),
      real("lambda", kDerived, "rad/s", 0.0, true, "indirect: estimator filter (s + lambda)^2", "= w0"),
      real("forgetting", kDerived, "1/s", 0.0, false, "indirect: RLS forgetting rate", "1 / tau_a"),
      real("g1", kDerived, "", 0.0, false, "PLL: AFC gain", "= g"),
      real("g2", kDerived, "", -kInf, false, "PLL: frequency-loop gain (< 0)", "-1 / (2 tau_a)"),
      real("a", kDerived, "rad/s", -kInf, false, "PLL: loop filter zero, F = (s+a)/(s+b)", "= b"),
      real("b", kDerived, "rad/s", 0.0, true, "PLL: loop filter pole", "= a (F = 1)"),
      bounded(real("horizon", horizon, "s", 0.0, true, "simulated time", user_loop ? "required" : ""), kMaxHorizon),
      bounded(real("window_fraction", 0.3, "", 0.0, true, "metrics window: last fraction of the horizon"), 1.0),
      real("rtol", kDerived, "", 0.0, true, "relative tolerance", "1e-6; 1e-7 for adaptive_indirect"),
      real("atol", 1e-9, "", 0.0, true, "absolute tolerance"),
      choice("integrator", {"auto", "exact", "adams", "bdf", "erk", "dopri5"},
             "auto: exact for the linear loops at the constant profile (none, didf_averaged, afc_known, afc_fixed "
             "exactly discretised; didf by its one-period map), else dopri5 (own Dormand-Prince 5(4)); adams, "
             "bdf = CVODE; erk = ARKODE Dormand-Prince 5(4)"),
      bounded(real("max_steps", 1e6, "", 1.0, false, "solver step limit for the whole run"), 1e9, Kind::kInteger),
  };
  return p;
}

std::vector<DisturbanceScenario> make_scenarios() {
  std::vector<DisturbanceScenario> scenarios;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ParameterSpec> loop = common_parameters(nan, 1.0, nan);
  loop.push_back(expression("plant", "", "plant G(s): expression in s, zpk(...) or ss(...) (required)"));
  loop.push_back(expression("controller", "1", "controller K(s): expression in s, zpk(...) or ss(...)"));
  scenarios.push_back({"loop", "a user's loop: plant G and controller K as expressions, e = r - y, u = K e + d - c",
                       ParameterSchema(std::move(loop)), "", ""});
  scenarios.push_back({"didf_ex1",
                       "DIDF Example 1: G = 100/(s+100), K = 1, A_d = 1, w0 = w_d = 100 rad/s",
                       ParameterSchema(common_parameters(100.0, 1.0, 1.0)), "100/(s+100)", "1"});
  std::vector<ParameterSpec> ex2 = common_parameters(std::numbers::pi, 2.0, 30.0);
  ex2.push_back(real("kc", 5.0, "", 0.0, true,
                     "controller gain of K = kc (s+3.5)/(s+2.5); the paper's 50 is unstable (assumed 5)"));
  scenarios.push_back({"didf_ex2",
                       "DIDF Example 2: G = 50/(s(s^2+15s+50)), K = kc (s+3.5)/(s+2.5), A_d = 2, w0 = pi",
                       ParameterSchema(std::move(ex2)), "50/(s*(s^2+15*s+50))", "kc*(s+3.5)/(s+2.5)"});
  return scenarios;
}

}  // namespace

ModelExpression point_model(const std::string& text, std::string_view label, const ParameterSet& values) {
  ModelExpression model = ModelExpression::parse(text, label);
  check_model_names(model, values);
  return model;
}

void check_model_names(const ModelExpression& model, const ParameterSet& values) {
  for (const NameUse& use : model.names()) {
    const ParameterSpec* spec = values.schema().find(use.name);
    if (spec == nullptr || spec->is_text()) {
      throw InputError(model.message_at(use.position, fmt::format("unknown name '{}'{}", use.name,
                                                                   spec == nullptr ? "" : " (a text parameter)")));
    }
    if (std::isnan(values.number(use.name))) {
      throw InputError(model.message_at(use.position, fmt::format("'{}' has no value (give it in [fixed] or [grid])", use.name)));
    }
  }
}

TransferFunction point_transfer_function(const std::string& text, std::string_view label, const ParameterSet& values) {
  return point_model(text, label, values).transfer_function([&](std::string_view name) { return values.number(name); });
}

const std::vector<DisturbanceScenario>& disturbance_scenarios() {
  static const std::vector<DisturbanceScenario> scenarios = make_scenarios();
  return scenarios;
}

const DisturbanceScenario& find_disturbance_scenario(const std::string& name) {
  for (const auto& s : disturbance_scenarios()) if (s.name == name) return s;
  throw InputError(unknown_name("scenario", name, {"loop", "didf_ex1", "didf_ex2"}));
}

std::pair<std::string, std::string> loop_texts(const DisturbanceScenario& scenario, const ParameterSet& values) {
  if (!scenario.plant.empty()) return {scenario.plant, scenario.controller};
  return {values.choice("plant"), values.choice("controller")};
}

FeedbackLoop scenario_loop(const DisturbanceScenario& scenario, const ParameterSet& values) {
  const auto [plant, controller] = loop_texts(scenario, values);
  if (plant.empty()) throw InputError(fmt::format("scenario {} needs plant (an expression in s)", scenario.name));
  TransferFunction g = point_transfer_function(plant, "plant", values);
  TransferFunction k = point_transfer_function(controller, "controller", values);
  try {
    return FeedbackLoop(std::move(g), std::move(k));
  } catch (const InputError& e) {
    throw InputError(fmt::format("plant \"{}\" with controller \"{}\": {}", plant, controller, e.what()));
  }
}

FeedbackLoop scenario_loop(const std::string& scenario, double kc) {
  const DisturbanceScenario& preset = find_disturbance_scenario(scenario);
  if (preset.plant.empty()) throw InputError(fmt::format("scenario {} is not a preset loop", scenario));
  ParameterSet values = preset.schema.defaults();
  if (preset.schema.find("kc") != nullptr) values.assign(preset.schema.parse("kc", canonical_number(kc), scenario));
  return scenario_loop(preset, values);
}

ScenarioRun build_scenario_run(const DisturbanceScenario& scenario, const ParameterSet& v) {
  for (const char* required : {"w_d", "horizon"}) {
    if (std::isnan(v.number(required))) {
      throw InputError(fmt::format("scenario {} needs {} ({})", scenario.name, required,
                                   scenario.schema.find(required)->description));
    }
  }
  DisturbanceSignal d;
  d.amplitude = v.number("A_d");
  d.phase0 = v.number("phi_d");
  d.profile = parse_frequency_profile(v.choice("profile"));
  d.w_d = v.number("w_d");
  d.w_d2 = v.given("w_d2") ? v.number("w_d2") : d.w_d;
  d.t_s = v.given("t_s") ? v.number("t_s") : 0.5 * v.number("horizon");
  d.drift_rate = v.number("drift_rate");
  d.dw = v.number("dw");
  d.w_m = v.number("w_m");

  CancellationSettings s;
  s.method = parse_method(v.choice("method"));
  s.w0 = std::isnan(v.number("w0")) ? d.w_d : v.number("w0");
  s.l = v.number("l");
  s.injection = parse_injection(v.choice("injection"));
  s.shifter = parse_phase_shifter(v.choice("shifter"));
  s.rho = v.number("rho");
  s.theta2 = v.number("theta2");
  s.tau_a = v.number("tau_a");
  s.g = v.number("g");
  s.lambda = v.number("lambda");
  s.forgetting = v.number("forgetting");
  s.g1 = v.number("g1");
  s.g2 = v.number("g2");
  s.a = v.number("a");
  s.b = v.number("b");

  ScenarioRun run{Experiment{scenario_loop(scenario, v), d, v.number("r"), s}, {}, std::nullopt};
  const CoefficientDesign design = parse_coefficient_design(v.choice("design"));
  if (design == CoefficientDesign::kManual) {
    if (is_didf(s.method) && (!v.given("kp") || !v.given("kq"))) {
      throw InputError("design = manual needs both kp and kq");
    }
    run.experiment.settings.kp = v.given("kp") ? v.number("kp") : 0.0;
    run.experiment.settings.kq = v.given("kq") ? v.number("kq") : 0.0;
  } else {
    if (v.given("kp") || v.given("kq")) {
      throw InputError(fmt::format("kp and kq are only used with design = manual (design = {})",
                                   v.choice("design")));
    }
    if (is_didf(s.method)) {
      run.design = design_didf_coefficients(run.experiment.loop, s.w0, s.l, design);
      run.experiment.settings.kp = run.design->kp;
      run.experiment.settings.kq = run.design->kq;
    }
  }
  SimulationOptions& o = run.options;
  o.horizon = v.number("horizon");
  o.window_fraction = v.number("window_fraction");
  // At 1e-6 the indirect method's attenuation was 0.021 dB off a tight reference
  // (didf_ex1, w_d = 100 rad/s); 1e-7 brings it within 0.01 dB for 1.2x its time
  // (docs/methods.md, "Accuracy of each method").
  o.rtol = v.given("rtol") ? v.number("rtol") : s.method == Method::kAdaptiveIndirect ? kIndirectRtol : kDefaultRtol;
  o.atol = v.number("atol");
  o.integrator = parse_integrator(v.choice("integrator"));
  o.max_steps = static_cast<long>(v.number("max_steps"));
  return run;
}

}  // namespace ctrlsweep::disturbance
