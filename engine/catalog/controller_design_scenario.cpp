#include "engine/catalog/controller_design_scenario.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "engine/catalog/loop_metric_columns.hpp"
#include "engine/catalog/target_design.hpp"
#include "engine/catalog/transient_scenario.hpp"
#include "engine/common/input_error.hpp"
#include "engine/common/same_bits.hpp"
#include "engine/controller/output_feedback.hpp"
#include "engine/controller/state_feedback.hpp"
#include "engine/disturbance/scenarios.hpp"
#include "engine/numerics/significant_digits.hpp"
#include "engine/transient/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

using Kind = ParameterSpec::Kind;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ParameterSpec spec(std::string name, Kind kind, std::string text, double max, std::string description,
                   std::vector<std::string> choices = {}) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = kNaN;
  s.default_text = std::move(text);
  s.choices = std::move(choices);
  s.min = 0;
  s.max = max;
  s.description = std::move(description);
  return s;
}

ParameterSchema controller_design_schema() {
  return ParameterSchema({
      spec("design", Kind::kChoice, "cra", 0, "target P(s) of the closed loop (the methods axis)",
           {"cra", "cdm", "dominant", "poly"}),
      spec("plant", Kind::kExpression, "", 0, "plant G(s): expression in s, zpk(...) or ss(...) (required)"),
      spec("feedback", Kind::kChoice, "output", 0,
           "output: controller B_c/A_c by the Diophantine equation; state: u = -K x + N r", {"output", "state"}),
      spec("controller_order", Kind::kInteger, "n - 1 (+ 1 with integral)", kMaxDesignOrder,
           "output feedback: order m of the controller (the minimum, or one more for a strictly proper one)"),
      spec("integral", Kind::kChoice, "no", 0, "output feedback: integral action, A_c(0) = 0", {"no", "yes"}),
      target_parameter("alpha"),
      target_parameter("tau"),
      target_parameter("gamma"),
      target_parameter("poles"),
      spec("den", Kind::kList, "", 0, "poly: target P(s), highest power first"),
      target_parameter("scaling"),
      target_parameter("k"),
  });
}

std::string transfer_function_text(const TransferFunction& tf) {
  return fmt::format("({})/({})", join_highest_first(tf.numerator()), join_highest_first(tf.denominator()));
}

std::string gain_text(const Eigen::RowVectorXd& gain) {
  std::string text = "[";
  for (Eigen::Index i = 0; i < gain.size(); ++i) {
    if (i != 0) text += ',';
    append_significant(text, gain(i), 10);
  }
  return text + "]";
}

// What one point designs: the closed loop's polynomial, the two reference responses and
// the open loop.
struct DesignedLoop {
  Polynomial characteristic;
  std::vector<std::complex<double>> poles;  // its roots, where the design has them (state feedback)
  TransferFunction output{Polynomial{1.0}, Polynomial{1.0}};  // y / r
  TransferFunction effort{Polynomial{1.0}, Polynomial{1.0}};  // u / r
  TransferFunction open_loop{Polynomial{0.0}, Polynomial{1.0}};
  std::string controller;
  int controller_order = -1;  // -1: state feedback
  double reference_gain = 0.0;
  double coefficient_error = 0.0;
};

// The workspace's designer for `plant` and `options`: the cached one where `made_for` says
// it was made for both, else a new one (constructed from them, which may throw).
template <class Designer, class Plant, class Options, class MadeFor>
const Designer& designer_for(std::optional<Designer>& cached, const Plant& plant, const Options& options,
                             const MadeFor& made_for) {
  if (!cached || !made_for(*cached)) {
    cached.reset();
    cached.emplace(plant, options);
  }
  return *cached;
}

const OutputFeedbackDesigner& output_designer(std::optional<OutputFeedbackDesigner>& cached, const TransferFunction& plant,
                                              const OutputFeedbackOptions& options) {
  return designer_for(cached, plant, options, [&](const OutputFeedbackDesigner& d) {
    return same_bits(d.plant().numerator().coefficients(), plant.numerator().coefficients()) &&
           same_bits(d.plant().denominator().coefficients(), plant.denominator().coefficients()) &&
           d.options().controller_order == options.controller_order && d.options().integral == options.integral &&
           d.options().common_factor_rcond == options.common_factor_rcond;
  });
}

const StateFeedbackDesigner& state_designer(std::optional<StateFeedbackDesigner>& cached, const StateSpace& plant,
                                            const PolePlacementOptions& options) {
  return designer_for(cached, plant, options, [&](const StateFeedbackDesigner& d) {
    const StateSpace& p = d.plant();
    return same_bits(p.a(), plant.a()) && same_bits(p.b(), plant.b()) && same_bits(p.c(), plant.c()) &&
           same_bits(p.d(), plant.d()) && d.options().uncontrollable_rcond == options.uncontrollable_rcond &&
           d.options().compare_with_target_roots == options.compare_with_target_roots;
  });
}

// `memory`: the workspace's last plant (reused while the text and its values repeat) and
// its output-feedback designer.
DesignedLoop design_loop(const ParameterSet& v, TransientWorkspace& memory) {
  PointModelCache& cache = memory.plant;
  const std::string& plant_text = v.choice("plant");
  if (plant_text.empty()) throw InputError("controller_design needs plant (an expression in s, zpk(...) or ss(...))");
  const ModelExpression& model = cache.model(plant_text, "plant", v);
  const bool state = v.choice("feedback") == "state";
  const bool integral = v.choice("integral") == "yes";
  DesignedLoop loop;
  if (state) {
    if (v.given("controller_order") || integral) {
      throw InputError("controller_order and integral are output-feedback parameters (feedback = state)");
    }
    // The realization as given (ss) or the controllable canonical one; its order is n.
    const StateSpace& realization = cache.state_space(plant_text, "plant", v);
    if (realization.states() < 1) throw InputError(model.message_at(1, "the plant has no dynamics (order 0)"));
    const TargetDesign target = build_target_design(v, realization.states(), false);
    PolePlacementOptions placement;
    placement.compare_with_target_roots = false;  // coefficient_error checks the placement
    const StateFeedbackDesign d = state_designer(memory.state_designer, realization, placement).design(target.denominator);
    const double nr = d.reference_gain;
    loop.characteristic = d.characteristic;
    loop.poles = d.placement.poles;  // the eigenvalues of A - BK, whose product P is
    loop.output = TransferFunction(d.plant_numerator * nr, d.characteristic);
    loop.effort = TransferFunction(d.plant_characteristic * nr, d.characteristic);
    loop.open_loop = d.open_loop;
    loop.controller = gain_text(d.placement.gain);
    loop.reference_gain = nr;
    loop.coefficient_error = d.max_coefficient_error;
    return loop;
  }
  const TransferFunction& plant = cache.transfer_function(plant_text, "plant", v);
  if (!plant.is_proper()) {
    throw InputError(model.message_at(1, fmt::format("improper plant (numerator degree {} > denominator degree {})",
                                                     plant.numerator().degree(), plant.denominator().degree())));
  }
  const int n = plant.denominator().degree();
  if (n < 1) throw InputError(model.message_at(1, "the plant has no dynamics (order 0)"));
  OutputFeedbackOptions options;
  options.integral = integral;
  const int m = v.given("controller_order") ? static_cast<int>(v.number("controller_order"))
                                            : minimum_controller_order(n, integral);
  options.controller_order = m;
  if (n + m > kMaxDesignOrder) {
    throw InputError(fmt::format("plant order {} with a controller of order {} makes a closed loop of order {} (at most {})",
                                 n, m, n + m, kMaxDesignOrder));
  }
  const TargetDesign target = [&] {
    try {
      return build_target_design(v, n + m, true);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} (a plant of order {} with a controller of order {} has a closed loop of order {})",
                                   e.what(), n, m, n + m));
    }
  }();
  const OutputFeedbackDesign d = output_designer(memory.output_designer, plant, options).design(target.denominator);
  const double t0 = d.reference_gain;
  loop.characteristic = d.characteristic;
  loop.output = TransferFunction(plant.numerator() * t0, d.characteristic);
  loop.effort = TransferFunction(plant.denominator() * t0, d.characteristic);
  loop.open_loop = d.controller * plant;
  loop.controller = transfer_function_text(d.controller);
  loop.controller_order = d.controller_order;
  loop.reference_gain = t0;
  loop.coefficient_error = d.max_coefficient_error;
  return loop;
}

class ControllerDesignScenario final : public Scenario {
 public:
  ControllerDesignScenario() : schema_(controller_design_schema()), columns_(transient_family_columns()) {}

  std::string_view name() const override { return "controller_design"; }
  std::string_view description() const override {
    return "a controller for a given plant (output feedback by the Diophantine equation, or state feedback) that "
           "places a CRA, CDM, dominant-pole or given P(s); step response, control effort and loop margins";
  }
  Family family() const override { return Family::kTransient; }
  const ParameterSchema& schema() const override { return schema_; }
  std::string_view method_parameter() const override { return "design"; }
  const std::vector<ResultColumn>& result_columns() const override { return columns_; }
  void check(const ParameterSet& values) const override {
    TransientWorkspace memory;
    (void)design_loop(values, memory);
  }
  bool uses_parameter(std::string_view design, std::string_view parameter) const override {
    return target_uses_parameter(design, parameter);
  }
  std::unique_ptr<ScenarioWorkspace> make_workspace() const override {
    return std::make_unique<TransientWorkspace>();
  }

  PointOutcome evaluate(const ParameterSet& v, ScenarioWorkspace& workspace,
                        const EvaluateOptions& options) const override {
    TransientWorkspace& memory = static_cast<TransientWorkspace&>(workspace);
    const DesignedLoop loop = design_loop(v, memory);
    const Polynomial& p = loop.characteristic;
    PointOutcome out;
    CellRow row(columns_);
    // Cells set in the columns' order (CellRow looks each name up from the last one set).
    row.set("design", v.choice("design"));
    row.set("base", std::string("none"));
    row.set("k", v.number("k"));
    row.set("scaling", v.choice("scaling"));
    std::vector<std::complex<double>> poles = loop.poles.empty() ? p.roots() : loop.poles;
    const bool stable = set_polynomial_columns(row, p, poles);
    const auto set_design_and_loop_columns = [&](const TransientAnalysis* effort) {
      row.set("plant", v.choice("plant"));
      row.set("feedback", v.choice("feedback"));
      row.set("controller", loop.controller);
      if (loop.controller_order >= 0) row.set("controller_order", static_cast<long long>(loop.controller_order));
      row.set("reference_gain", real_cell(loop.reference_gain));
      row.set("coefficient_error", real_cell(loop.coefficient_error));
      if (effort != nullptr) row.set("peak_control_effort", real_cell(effort->step.peak));
      set_loop_metrics(row, loop.open_loop, poles);
    };
    if (!stable) {
      set_design_and_loop_columns(nullptr);
      out.status = "unstable";
      out.message = fmt::format("the designed closed loop has a pole with real part {:.6g} >= 0",
                                pole_metrics(poles).max_real_part);
      out.cells = row.take();
      return out;
    }
    TransientAnalysisOptions effort_options;
    effort_options.frequency = false;
    effort_options.pole_metrics = false;  // the output's are stored
    effort_options.metrics.peak_only = true;  // peak_control_effort is all it gives
    effort_options.step.stop_once_peak_is_bounded = true;
    const TransientAnalysis effort = analyze_transient(loop.effort, poles, effort_options, memory.analysis);
    const TransientAnalysis a = analyze_transient(loop.output, poles, TransientAnalysisOptions{}, memory.analysis);
    set_analysis_columns(row, a);
    set_design_and_loop_columns(&effort);
    out.cells = row.take();
    if (options.keep_trace) append_step_trace(out.trace, loop.output, options.max_trace_samples);
    return out;
  }

 private:
  ParameterSchema schema_;
  std::vector<ResultColumn> columns_;
};

}  // namespace

std::unique_ptr<Scenario> make_controller_design_scenario() { return std::make_unique<ControllerDesignScenario>(); }

}  // namespace ctrlsweep
