// ctrlsweep scenarios, design didf, simulate: the disturbance-cancellation family.
#include <fstream>
#include <memory>
#include <ostream>
#include <string>

#include <fmt/format.h>

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/common/input_error.hpp"
#include "engine/disturbance/oscillation_estimate.hpp"
#include "engine/disturbance/scenarios.hpp"
#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/exit_codes.hpp"
#include "sweeps/cli/json_output.hpp"
#include "sweeps/cli/number_validators.hpp"
#include "sweeps/cli/text_table.hpp"
#include "sweeps/model_parameters.hpp"

namespace ctrlsweep::cli {
namespace {

using namespace ctrlsweep::disturbance;

Json complex_json(std::complex<double> z) { return Json::array({json_number(z.real()), json_number(z.imag())}); }

std::string format_complex(std::complex<double> z) {
  return fmt::format("{} {} {}j", format_number(z.real()), z.imag() < 0 ? "-" : "+",
                     format_number(std::abs(z.imag())));
}

}  // namespace

void build_scenarios_command(CLI::App& scenarios, const CommandContext& context) {
  std::ostream& out = context.out;
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = &scenarios;
  cmd->add_flag("--json", *json, "print JSON");
  cmd->callback([json, &out] {
    Json all = Json::array();
    for (const auto& registered : scenario_registry()) {
      const Scenario& scenario = *registered;
      Json params = Json::array();
      TextTable table({"parameter", "default", "unit", "range / choices", "description"});
      for (const auto& p : scenario.schema().specs()) {
        const bool is_choice = p.is_text();
        const std::string def = is_choice || std::isnan(p.default_value) ? p.default_text
                                                                           : format_number(p.default_value);
        std::string range;
        if (p.kind == ParameterSpec::Kind::kList) {
          range = "list of numbers a,b,c";
        } else if (p.kind == ParameterSpec::Kind::kComplexList) {
          range = "list of complex numbers -1+2j,-1-2j,...";
        } else if (p.kind == ParameterSpec::Kind::kExpression) {
          range = "model: expression in s, zpk(...), ss(...)";
        } else if (is_choice) {
          range = fmt::format("{}", fmt::join(p.choices, "|"));
        } else {
          range = fmt::format("{} {}", p.min_exclusive ? ">" : ">=", format_number(p.min));
          if (std::isfinite(p.max)) range += fmt::format(", <= {}", format_number(p.max));
          if (p.kind == ParameterSpec::Kind::kInteger) range += ", integer";
        }
        table.add_row({p.name, def, p.unit, range, p.description});
        Json o;
        o["name"] = p.name;
        o["type"] = p.kind == ParameterSpec::Kind::kList          ? "list"
                    : p.kind == ParameterSpec::Kind::kComplexList ? "complex_list"
                    : p.kind == ParameterSpec::Kind::kExpression  ? "expression"
                    : is_choice                                   ? "choice"
                    : p.kind == ParameterSpec::Kind::kInteger     ? "integer"
                                                                  : "real";
        o["default"] = is_choice ? Json(p.default_text) : json_number(p.default_value);
        if (!is_choice && std::isnan(p.default_value)) o["default_rule"] = p.default_text;
        o["unit"] = p.unit;
        if (p.kind == ParameterSpec::Kind::kChoice) o["choices"] = p.choices;
        else {
          o["min"] = json_number(p.min);
          o["min_exclusive"] = p.min_exclusive;
          o["max"] = json_number(p.max);
        }
        o["description"] = p.description;
        params.push_back(o);
      }
      if (*json) {
        all.push_back({{"name", std::string(scenario.name())}, {"family", std::string(to_string(scenario.family()))},
                       {"method_parameter", std::string(scenario.method_parameter())},
                       {"description", std::string(scenario.description())}, {"parameters", params}});
      } else {
        out << scenario.name() << " (" << to_string(scenario.family()) << "; methods set `"
            << scenario.method_parameter() << "`): " << scenario.description() << "\n" << table.render() << "\n";
      }
    }
    if (*json) out << all.dump(2) << "\n";
  });
}

void add_design_didf(CLI::App& design, std::ostream& out) {
  struct Options {
    std::string scenario = "didf_ex1", method = "math", injection = "subtract", shifter = "allpass";
    double w0 = std::numeric_limits<double>::quiet_NaN(), l = 1.0, kc = 5.0;
    std::vector<double> check_l;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = design.add_subcommand("didf", "complex DIDF coefficients and the root locus in l");
  cmd->add_option("--scenario", o->scenario, "didf_ex1 | didf_ex2")->capture_default_str();
  cmd->add_option("--w0", o->w0, "design frequency (default: the scenario's)")->check(finite_number(true));
  cmd->add_option("--method", o->method, "math | nyquist")->capture_default_str();
  cmd->add_option("--l", o->l, "dither amplitude")->check(finite_number(true))->capture_default_str();
  cmd->add_option("--kc", o->kc, "didf_ex2 controller gain")->check(finite_number())->capture_default_str();
  cmd->add_option("--injection", o->injection, "subtract | add (root locus sign)")->capture_default_str();
  cmd->add_option("--shifter", o->shifter, "allpass | derivative (real locus)")->capture_default_str();
  cmd->add_option("--check-l", o->check_l,
                  "dither amplitudes at which to compare the predicted rightmost root with a "
                  "simulated dithered run (step reference, no disturbance)")
      ->delimiter(',')
      ->check(finite_number(true));
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &out] {
    const DisturbanceScenario& scenario = find_disturbance_scenario(o->scenario);
    const double w0 = std::isnan(o->w0) ? scenario.schema.find("w0")->default_value : o->w0;
    const FeedbackLoop loop = scenario_loop(o->scenario, o->kc);
    const CoefficientDesign method = parse_coefficient_design(o->method);
    if (method == CoefficientDesign::kManual) throw InputError("--method: manual has nothing to design (use math or nyquist)");
    const DidfCoefficients c = design_didf_coefficients(loop, w0, o->l, method);
    std::vector<double> grid;
    for (int i = 0; i <= 240; ++i) grid.push_back(std::pow(10.0, -2.0 + 4.0 * i / 240.0));
    const Injection injection = parse_injection(o->injection);
    const RootLocusResult locus =
        didf_root_locus(loop, c.kp, c.kq, w0, injection, parse_phase_shifter(o->shifter), grid);
    const auto crossing_json = [](const std::optional<StabilityCrossing>& x) {
      return x ? Json{{"l", x->l}, {"frequency", x->frequency}} : Json(nullptr);
    };
    const bool stable = loop.nominal_stable();
    // Describing-function prediction against simulation at the requested l.
    Json checks = Json::array();
    std::string check_text;
    for (double l : o->check_l) {
      std::vector<std::pair<std::string, std::string>> sets = {
          {"method", "didf"}, {"design", "manual"}, {"kp", fmt::format("{:.17g}", c.kp)},
          {"kq", fmt::format("{:.17g}", c.kq)}, {"l", fmt::format("{:.17g}", l)},
          {"injection", o->injection}, {"shifter", o->shifter}, {"A_d", "0"}, {"r", "1"},
          {"w0", fmt::format("{:.17g}", w0)}};
      if (o->scenario == "didf_ex2") sets.emplace_back("kc", fmt::format("{:.17g}", o->kc));
      ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve(sets, scenario.name));
      run.options.keep_trace = true;
      SolverWorkspace workspace;
      const ClosedLoopModel model(run.experiment);
      const SimulationResult sim = workspace.run(model, run.options);
      OscillationEstimate estimate = estimate_oscillation(sim.trace, 0.2 * run.options.horizon);
      // The dither's square repeats at 2 rho w0; the trace is sampled sim.trace[1].t - [0].t apart.
      if (sim.trace.size() > 2) {
        flag_forcing_alias(estimate, 2.0 * model.settings().rho * model.settings().w0, sim.trace[2].t - sim.trace[1].t);
      }
      const RootLocusResult at = didf_root_locus(loop, c.kp, c.kq, w0, injection,
                                                 parse_phase_shifter(o->shifter), {l});
      const auto rightmost = [](const std::vector<std::complex<double>>& roots) {
        return *std::max_element(roots.begin(), roots.end(),
                                 [](auto a, auto b) { return a.real() < b.real(); });
      };
      const auto ideal = rightmost(at.points[0].ideal_roots), real = rightmost(at.points[0].real_roots);
      checks.push_back({{"l", l}, {"status", std::string(to_string(sim.status))},
                        {"simulated_frequency", json_number(estimate.frequency)},
                        {"simulated_growth_rate", json_number(estimate.growth_rate)},
                        {"fit_reliable", estimate.reliable},
                        {"fit_frequency_spread", json_number(estimate.frequency_spread)},
                        {"fit_peak_scatter", json_number(estimate.peak_scatter)},
                        {"ideal_root", complex_json(ideal)}, {"real_root", complex_json(real)}});
      check_text += fmt::format("l = {}: simulated {} 1/s at {} rad/s ({}); ideal-j root {}; real-shifter root {}\n",
                                format_number(l), format_number(estimate.growth_rate, 4),
                                format_number(estimate.frequency, 5),
                                estimate.reliable ? "fit reliable: one mode"
                                                  : "fit unreliable: " + estimate.why_unreliable,
                                format_complex(ideal), format_complex(real));
    }
    if (o->json) {
      Json r;
      r["scenario"] = o->scenario;
      r["w0"] = w0;
      r["method"] = o->method;
      r["l"] = o->l;
      r["plant_response"] = complex_json(c.plant_response);
      r["open_loop_response"] = complex_json(c.open_loop_response);
      r["n"] = complex_json(c.n);
      r["n_d"] = complex_json(c.n_d);
      r["kp"] = c.kp;
      r["kq"] = c.kq;
      r["nominal_stable"] = stable;
      r["nominal_poles"] = json_complex_list(loop.nominal_poles());
      r["injection"] = o->injection;
      r["ideal_crossing"] = crossing_json(locus.ideal_crossing);
      r["real_crossing"] = crossing_json(locus.real_crossing);
      if (!o->check_l.empty()) r["prediction_check"] = checks;
      out << r.dump(2) << "\n";
      return;
    }
    out << fmt::format("DIDF design ({}) for {} at w0 = {} rad/s, l = {}\n", o->method, o->scenario,
                       format_number(w0), format_number(o->l));
    out << "G(j w0)   = " << format_complex(c.plant_response) << "\n";
    out << "G_n(j w0) = " << format_complex(c.open_loop_response) << "\n";
    out << "N         = " << format_complex(c.n) << "   (N = -1 / G_n)\n";
    out << "N_d       = " << format_complex(c.n_d) << "\n";
    out << fmt::format("kp = {}, kq = {}\n", format_number(c.kp, 8), format_number(c.kq, 8));
    if (!stable) out << "warning: the nominal loop is unstable (unstable_nominal)\n";
    const auto describe = [](const std::optional<StabilityCrossing>& x) {
      return x ? fmt::format("l = {} at {} rad/s", format_number(x->l), format_number(x->frequency))
               : std::string("none for l in [0.01, 100]");
    };
    out << "stability-boundary crossing (" << o->injection << "): ideal j " << describe(locus.ideal_crossing)
        << "; real shifter " << describe(locus.real_crossing) << "\n" << check_text;
  });
}

namespace {

void write_trace(const std::string& path, const std::vector<TraceSample>& trace) {
  const std::string temporary = path + ".partial";
  {
    std::ofstream file(temporary);
    if (!file) throw InputError(fmt::format("--trace: cannot write '{}'", path));
    file << "t,e,y,u,c,d,w_hat\n";
    for (const auto& s : trace) {
      file << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.t, s.e, s.y, s.u, s.c, s.d, s.w_hat);
    }
    if (!file) throw std::runtime_error(fmt::format("writing '{}' failed", path));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(fmt::format("cannot move the trace into '{}'", path));
  }
}

}  // namespace

void build_simulate_command(CLI::App& simulate, const CommandContext& context) {
  std::ostream& out = context.out;
  int& exit_code = context.exit_code;
  struct Options {
    std::string scenario, trace;
    std::vector<std::string> sets;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = &simulate;
  cmd->add_option("scenario", o->scenario, "loop | didf_ex1 | didf_ex2")->required();
  cmd->add_option("--set", o->sets, "parameter override key=value, repeatable (default: the scenario's defaults, see `ctrlsweep scenarios`)");
  cmd->add_option("--trace", o->trace, "write the sampled time series to this CSV file (default: none)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &out, &exit_code] {
    const DisturbanceScenario& scenario = find_disturbance_scenario(o->scenario);
    std::vector<std::pair<std::string, std::string>> overrides;
    for (const auto& set : o->sets) {
      const auto eq = set.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw InputError(fmt::format("--set '{}': expected key=value", set));
      }
      const std::string key = set.substr(0, eq);
      for (const auto& [earlier, value] : overrides) {
        if (earlier == key) throw InputError(fmt::format("--set {}: given twice ({} and {})", key, value, set.substr(eq + 1)));
      }
      overrides.emplace_back(key, set.substr(eq + 1));
    }
    const ParameterSchema schema = schema_for_overrides(scenario.schema, scenario.name, overrides);
    const ParameterSet values = schema.resolve(overrides, scenario.name);
    ScenarioRun run = build_scenario_run(scenario, values);
    run.options.keep_trace = !o->trace.empty();
    const ClosedLoopModel model(run.experiment);
    SolverWorkspace workspace;
    const SimulationResult result = workspace.run(model, run.options);
    if (result.status == RunStatus::kUnstableNominal) throw InputError("unstable_nominal: " + result.message);
    if (!o->trace.empty()) write_trace(o->trace, result.trace);
    const DisturbanceMetrics& m = result.metrics;
    const CancellationSettings& s = model.settings();
    if (o->json) {
      Json j;
      j["scenario"] = scenario.name;
      j["method"] = std::string(to_string(s.method));
      j["status"] = std::string(to_string(result.status));
      if (!result.message.empty()) j["message"] = result.message;
      j["w_d"] = run.experiment.disturbance.w_d;
      j["w0"] = s.w0;
      if (is_didf(s.method)) {
        j["l"] = s.l;
        j["kp"] = s.kp;
        j["kq"] = s.kq;
        j["injection"] = std::string(to_string(s.injection));
        j["shifter"] = std::string(to_string(s.shifter));
      }
      if (is_adaptive(s.method)) {
        j["g"] = s.g;
        j["tau_a"] = s.tau_a;
        if (s.method == Method::kAdaptivePll) {
          j["g1"] = s.g1;
          j["g2"] = s.g2;
          j["a"] = s.a;
          j["b"] = s.b;
        }
      }
      j["residual_amplitude"] = json_number(m.residual_amplitude);
      j["baseline_amplitude"] = json_number(m.baseline_amplitude);
      j["attenuation_db"] = json_number(m.attenuation_db);
      j["peak_error"] = json_number(m.peak_error);
      j["ise"] = json_number(m.ise);
      j["iae"] = json_number(m.iae);
      j["convergence_time"] = json_number(m.convergence_time);
      j["effort_rms"] = json_number(m.effort_rms);
      j["w_hat_final"] = json_number(m.w_hat_final);
      j["freq_error"] = json_number(m.freq_error);
      j["window_start"] = json_number(m.window_start);
      j["steps"] = result.stats.steps;
      j["rhs_evaluations"] = result.stats.rhs_evaluations;
      j["wall_time"] = result.stats.wall_seconds;
      out << j.dump(2) << "\n";
    } else {
      out << fmt::format("{} with method {}: status {}{}\n", scenario.name, to_string(s.method),
                         to_string(result.status), result.message.empty() ? "" : " (" + result.message + ")");
      TextTable table({"metric", "value"});
      for (const auto& [name, value] :
           std::vector<std::pair<const char*, double>>{{"residual_amplitude", m.residual_amplitude},
                                                       {"baseline_amplitude", m.baseline_amplitude},
                                                       {"attenuation_db", m.attenuation_db},
                                                       {"peak_error", m.peak_error},
                                                       {"ise", m.ise},
                                                       {"iae", m.iae},
                                                       {"convergence_time", m.convergence_time},
                                                       {"effort_rms", m.effort_rms},
                                                       {"w_hat_final", m.w_hat_final},
                                                       {"freq_error", m.freq_error}}) {
        table.add_row({name, format_number(value, 7)});
      }
      table.add_row({"steps", std::to_string(result.stats.steps)});
      table.add_row({"wall_time", format_number(result.stats.wall_seconds, 4) + " s"});
      out << table.render();
    }
    if (result.status == RunStatus::kSolverError) exit_code = kExitRuntimeFailure;
    if (result.status == RunStatus::kInterrupted) exit_code = kExitInterrupted;
  });
}


}  // namespace ctrlsweep::cli
