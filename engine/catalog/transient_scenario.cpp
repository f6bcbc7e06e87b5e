#include "engine/catalog/transient_scenario.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "engine/common/downsample.hpp"
#include "engine/common/input_error.hpp"
#include "engine/design/cdm.hpp"
#include "engine/design/characteristic_ratios.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/numerics/significant_digits.hpp"
#include "engine/scenario/parameter_schema.hpp"
#include "engine/transient/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

using Kind = ParameterSpec::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A given `order` is checked against a given polynomial or pole list; the default is not.
ParameterSpec given_significant(ParameterSpec s) {
  s.given_is_significant = true;
  return s;
}

ParameterSpec spec(std::string name, Kind kind, double value, std::string text, double min,
                   bool exclusive, double max, std::string description,
                   std::vector<std::string> choices = {}) {
  ParameterSpec s;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = value;
  s.default_text = std::move(text);
  s.choices = std::move(choices);
  s.min = min;
  s.min_exclusive = exclusive;
  s.max = max;
  s.description = std::move(description);
  return s;
}

ParameterSchema transient_schema() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return ParameterSchema({
      spec("design", Kind::kChoice, nan, "cra", 0, false, 0, "how P(s) is obtained (the methods axis)",
           {"cra", "cdm", "dominant", "scaled", "poly"}),
      given_significant(spec("order", Kind::kInteger, 4, "", 2, false, kMaxDesignOrder, "degree n of P(s) (cra, cdm, dominant)")),
      spec("alpha", Kind::kReal, 2.45, "", 0, true, kInf, "CRA alpha_1"),
      spec("tau", Kind::kReal, 1.0, "", 0, true, kInf, "generalized time constant a_1/a_0 (cra, cdm)"),
      spec("gamma", Kind::kList, nan, "", 0, false, 0,
           "CDM stability indices gamma_1..gamma_{n-1}, lowest index first (default: Manabe form)"),
      spec("poles", Kind::kComplexList, nan, "", 0, false, 0,
           "dominant: closed-loop poles (default -1+1j,-1-1j,-9,-10,... for the order)"),
      spec("base", Kind::kChoice, nan, "none", 0, false, 0, "scaled: example polynomial of the CRA paper",
           {"none", "ex1_4th", "butterworth6", "chebyshev7", "arbitrary5"}),
      spec("den", Kind::kList, nan, "", 0, false, 0, "scaled, poly: P(s), highest power first"),
      spec("num", Kind::kList, nan, "", 0, false, 0, "poly: numerator, highest power first (default a_0)"),
      spec("scaling", Kind::kChoice, nan, "ratio", 0, false, 0,
           "k-scaling: ratio (Theorem 2) or pulsatance (Theorem 1)", {"ratio", "pulsatance"}),
      spec("k", Kind::kReal, 1.0, "", 0, true, kInf, "scaling factor (1 = unscaled)"),
  });
}

std::vector<ResultColumn> transient_columns() {
  using T = ColumnType;
  return {
      {"design", T::kText, "design of P(s)"},
      {"base", T::kText, "example polynomial (scaled), else none"},
      {"order", T::kInteger, "degree of the final P(s)"},
      {"k", T::kReal, "scaling factor"},
      {"scaling", T::kText, "ratio | pulsatance"},
      {"alpha", T::kReal, "alpha_1 of the final P(s)"},
      {"tau", T::kReal, "a_1/a_0 of the final P(s)"},
      {"polynomial", T::kText, "final P(s), highest power first, 10 significant digits"},
      {"overshoot_pct", T::kReal, "percent overshoot"},
      {"undershoot_pct", T::kReal, "percent undershoot"},
      {"rise_time", T::kReal, "10-90 % rise time, s"},
      {"settling_time", T::kReal, "2 % settling time, s"},
      {"transient_time", T::kReal, "2 % of the largest deviation, s"},
      {"peak", T::kReal, "peak |y|"},
      {"peak_time", T::kReal, "time of the peak, s (inf: no overshoot)"},
      {"settling_min", T::kReal, "min y after the rise"},
      {"settling_max", T::kReal, "max y after the rise"},
      {"final_value", T::kReal, "DC gain"},
      {"bandwidth", T::kReal, "-3 dB bandwidth, rad/s"},
      {"resonant_peak_db", T::kReal, "max |G(jw)| / |G(0)| in dB"},
      {"monotone_magnitude", T::kInteger, "1 when |G(jw)| decreases monotonically"},
      {"stable", T::kInteger, "1 when every pole has a negative real part"},
      {"max_real_part", T::kReal, "largest pole real part"},
      {"min_damping_ratio", T::kReal, "smallest pole damping ratio"},
      {"ls_stable_condition", T::kInteger, "Lipatov-Sokolov sufficient stability condition holds"},
      {"ls_unstable_condition", T::kInteger, "Lipatov-Sokolov sufficient instability condition holds"},
  };
}

// Display text: the exact coefficients follow from the point's parameters (and
// `ctrlsweep design` prints them); 10 digits keep a results row short. The text of
// printf's %.10g (append_significant: std::to_chars' precision path is a visible share
// of a point, and fmt's falls back to Dragon4 for the large exponents of ratio-scaled
// coefficients).
std::string join_highest_first(const Polynomial& p) {
  const int degree = p.degree();
  std::string text;
  text.reserve(static_cast<std::size_t>(degree + 1) * 17);
  for (int i = degree; i >= 0; --i) {
    if (i != degree) text += ',';
    append_significant(text, p.coefficient(i), 10);
  }
  return text;
}

// The CRA paper's example polynomials: immutable constants, built once.
const Polynomial& base_polynomial(std::string_view name) {
  static const Polynomial ex1_4th = Polynomial::from_highest_first({0.01154, 0.08877, 0.3593, 0.909, 1});
  static const Polynomial butterworth6 =
      Polynomial::from_highest_first({1, 3.8637, 7.4641, 9.1416, 7.4641, 3.8637, 1});
  static const Polynomial chebyshev7 =
      Polynomial::from_highest_first({1, 1.6932, 3.1835, 3.1692, 2.7051, 1.4829, 0.5618, 0.1024});
  static const Polynomial arbitrary5 = Polynomial::from_highest_first({1.71, 2.97, 2.78, 2.05, 0.90, 0.21});
  if (name == "ex1_4th") return ex1_4th;
  if (name == "butterworth6") return butterworth6;
  if (name == "chebyshev7") return chebyshev7;
  if (name == "arbitrary5") return arbitrary5;
  throw InputError(fmt::format(
      "unknown base polynomial '{}' (expected ex1_4th, butterworth6, chebyshev7 or arbitrary5)", name));
}

struct TransientDesign {
  Polynomial denominator;
  Polynomial numerator;
};

TransientDesign build_design(const ParameterSet& v) {
  const std::string& design = v.choice("design");
  const int order = static_cast<int>(v.number("order"));
  const auto reject = [&](std::string_view key) {
    if (v.given(key)) throw InputError(fmt::format("{} is not used by design = {}", key, design));
  };
  Polynomial p;
  const Polynomial* source = &p;  // p, or one of the base polynomials (not copied)
  std::vector<double> num;
  if (design == "cra") {
    p = cra_polynomial(CraDesignOptions{.order = order, .alpha = v.number("alpha"), .tau = v.number("tau")});
  } else if (design == "cdm") {
    p = cdm_polynomial(CdmDesignOptions{.order = order, .tau = v.number("tau"), .gamma = v.list("gamma")});
  } else if (design == "dominant") {
    std::vector<std::complex<double>> poles = v.complex_list("poles");
    if (poles.empty()) {
      poles = {{-1.0, 1.0}, {-1.0, -1.0}};
      for (int i = 2; i < order; ++i) poles.emplace_back(-7.0 - i, 0.0);
    } else if (v.given("order") && static_cast<int>(poles.size()) != order) {
      throw InputError(fmt::format("poles: {} poles given for order = {}", poles.size(), order));
    }
    for (const auto& z : poles) {
      if (z.imag() == 0.0) continue;
      bool paired = false;
      for (const auto& w : poles) paired |= w == std::conj(z);
      if (!paired) throw InputError(fmt::format("poles: {}{:+}j has no complex conjugate", z.real(), z.imag()));
    }
    p = Polynomial::from_roots(poles);
  } else {  // scaled, poly
    const std::string& base = v.choice("base");
    const std::vector<double> den = v.list("den");
    if (design == "poly" && base != "none") throw InputError("base is not used by design = poly (give den)");
    if (base != "none" && !den.empty()) throw InputError("give either base or den, not both");
    if (base == "none" && den.empty()) {
      throw InputError(fmt::format("design = {} needs {}", design, design == "poly" ? "den" : "base or den"));
    }
    if (design == "scaled") reject("num");
    if (base != "none") {
      source = &base_polynomial(base);
    } else {
      if (den.front() == 0.0) throw InputError("den: leading coefficient is zero");
      p = Polynomial::from_highest_first(den);
    }
    if (source->degree() < 1) throw InputError("den: P(s) must have degree >= 1");
    if (v.given("order") && source->degree() != order) {
      throw InputError(fmt::format("order = {} but P(s) has degree {}", order, source->degree()));
    }
    num = v.list("num");
  }
  const double k = v.number("k");
  if (!num.empty() && k != 1.0) throw InputError("k-scaling applies to all-pole G = a_0/P(s): drop num or use k = 1");
  Polynomial scaled = apply_k_scaling(*source, k, parse_k_scaling(v.choice("scaling")));
  if (scaled.coefficient(0) == 0.0) throw InputError("P(0) = 0: G = a_0/P(s) has no DC gain");
  Polynomial numerator = num.empty() ? Polynomial{scaled.coefficient(0)} : Polynomial::from_highest_first(num);
  if (numerator.degree() > scaled.degree()) throw InputError("num: improper transfer function");
  return {std::move(scaled), std::move(numerator)};
}

// One thread's reusable memory for its points.
struct TransientWorkspace final : ScenarioWorkspace {
  TransientAnalysisWorkspace analysis;
};

class TransientScenario final : public Scenario {
 public:
  TransientScenario() : schema_(transient_schema()), columns_(transient_columns()) {}

  std::string_view name() const override { return "transient"; }
  std::string_view description() const override {
    return "step, frequency and pole metrics of G = a_0/P(s) by CRA, CDM, dominant poles or k-scaling";
  }
  Family family() const override { return Family::kTransient; }
  const ParameterSchema& schema() const override { return schema_; }
  std::string_view method_parameter() const override { return "design"; }
  const std::vector<ResultColumn>& result_columns() const override { return columns_; }
  void check(const ParameterSet& values) const override { (void)build_design(values); }
  // As build_design reads them; order, scaling and k belong to every design.
  bool uses_parameter(std::string_view design, std::string_view parameter) const override {
    if (parameter == "alpha") return design == "cra";
    if (parameter == "tau") return design == "cra" || design == "cdm";
    if (parameter == "gamma") return design == "cdm";
    if (parameter == "poles") return design == "dominant";
    if (parameter == "base") return design == "scaled";
    if (parameter == "den") return design == "scaled" || design == "poly";
    if (parameter == "num") return design == "poly";
    return true;
  }
  std::unique_ptr<ScenarioWorkspace> make_workspace() const override {
    return std::make_unique<TransientWorkspace>();
  }

  // `workspace` comes from this scenario's make_workspace().
  PointOutcome evaluate(const ParameterSet& v, ScenarioWorkspace& workspace,
                        const EvaluateOptions& options) const override {
    TransientDesign design = build_design(v);
    const TransferFunction tf(std::move(design.numerator), std::move(design.denominator));
    const Polynomial& p = tf.denominator();
    // The ratios are defined for coefficients of one sign, which stability needs: a
    // polynomial with a zero coefficient or a change of sign has none, and is unstable,
    // as its poles show (a status with the pole columns, not an invalid point).
    const double lead = p.coefficient(p.degree());
    bool one_sign = true;
    for (int i = 0; i <= p.degree(); ++i) one_sign = one_sign && p.coefficient(i) * lead > 0.0;
    // (A conditional between p and a temporary would copy p: the negated one only where needed.)
    const CoefficientRatios ratios = !one_sign   ? CoefficientRatios{}
                                     : lead > 0.0 ? coefficient_ratios(p)
                                                  : coefficient_ratios(p * -1.0);
    const LipatovSokolovTest ls = one_sign ? lipatov_sokolov(ratios.alpha) : LipatovSokolovTest{};

    PointOutcome out;
    CellRow row(columns_);
    row.set("design", v.choice("design"));
    row.set("base", v.choice("base"));
    row.set("order", static_cast<long long>(p.degree()));
    row.set("k", v.number("k"));
    row.set("scaling", v.choice("scaling"));
    row.set("alpha", ratios.alpha.empty() ? Cell{} : real_cell(ratios.alpha.front()));
    row.set("tau", one_sign ? real_cell(ratios.tau) : Cell{});
    row.set("polynomial", join_highest_first(p));
    if (one_sign) {
      row.set("ls_stable_condition", static_cast<long long>(ls.stability_condition_holds));
      row.set("ls_unstable_condition", static_cast<long long>(ls.instability_condition_holds));
    }

    std::vector<std::complex<double>> poles = tf.poles();
    const PoleMetrics pm = pole_metrics(poles);
    row.set("stable", static_cast<long long>(pm.stable));
    row.set("max_real_part", real_cell(pm.max_real_part));
    row.set("min_damping_ratio", real_cell(pm.min_damping_ratio));
    if (!pm.stable) {
      out.status = "unstable";
      out.message = fmt::format("P(s) has a pole with real part {:.6g} >= 0", pm.max_real_part);
      out.cells = row.take();
      return out;
    }
    const TransientAnalysis a = analyze_transient(tf, std::move(poles), TransientAnalysisOptions{},
                                                  static_cast<TransientWorkspace&>(workspace).analysis);
    const StepMetrics& s = a.step;
    row.set("overshoot_pct", real_cell(s.overshoot_pct));
    row.set("undershoot_pct", real_cell(s.undershoot_pct));
    row.set("rise_time", real_cell(s.rise_time));
    row.set("settling_time", real_cell(s.settling_time));
    row.set("transient_time", real_cell(s.transient_time));
    row.set("peak", real_cell(s.peak));
    row.set("peak_time", real_cell(s.peak_time));
    row.set("settling_min", real_cell(s.settling_min));
    row.set("settling_max", real_cell(s.settling_max));
    row.set("final_value", real_cell(s.final_value));
    row.set("bandwidth", real_cell(a.frequency.bandwidth));
    row.set("resonant_peak_db", real_cell(a.frequency.resonant_peak_db));
    row.set("monotone_magnitude", static_cast<long long>(a.frequency.monotone_magnitude));
    out.cells = row.take();
    if (options.keep_trace) {
      const StepTrace trace = step_trace(tf);
      out.trace.signals = {"y"};
      for (int k : downsample_indices(static_cast<int>(trace.times.size()), options.max_trace_samples)) {
        out.trace.samples.push_back({trace.times[static_cast<std::size_t>(k)], trace.values[static_cast<std::size_t>(k)]});
      }
    }
    return out;
  }

 private:
  ParameterSchema schema_;
  std::vector<ResultColumn> columns_;
};

}  // namespace

Polynomial transient_base_polynomial(std::string_view name) { return base_polynomial(name); }

std::unique_ptr<Scenario> make_transient_scenario() { return std::make_unique<TransientScenario>(); }

}  // namespace ctrlsweep
