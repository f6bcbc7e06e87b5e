#include "engine/catalog/target_design.hpp"

#include <complex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "engine/design/cdm.hpp"
#include "engine/design/cra.hpp"
#include "engine/design/k_scaling.hpp"

namespace ctrlsweep {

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
  throw InputError(unknown_name("base polynomial", name, {"ex1_4th", "butterworth6", "chebyshev7", "arbitrary5"}));
}

TargetDesign build_target_design(const ParameterSet& v, int order, bool order_fixed) {
  const std::string& design = v.choice("design");
  const auto has = [&](std::string_view key) { return v.schema().find(key) != nullptr; };
  const auto reject = [&](std::string_view key) {
    if (has(key) && v.given(key)) throw InputError(fmt::format("{} is not used by design = {}", key, design));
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
    } else if (order_fixed && static_cast<int>(poles.size()) != order) {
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
    static const std::string none = "none";
    const std::string& base = has("base") ? v.choice("base") : none;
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
    if (order_fixed && source->degree() != order) {
      throw InputError(fmt::format("order = {} but P(s) has degree {}", order, source->degree()));
    }
    if (has("num")) num = v.list("num");
  }
  const double k = v.number("k");
  if (!num.empty() && k != 1.0) throw InputError("k-scaling applies to all-pole G = a_0/P(s): drop num or use k = 1");
  Polynomial scaled = apply_k_scaling(*source, k, parse_k_scaling(v.choice("scaling")));
  if (scaled.coefficient(0) == 0.0) throw InputError("P(0) = 0: G = a_0/P(s) has no DC gain");
  Polynomial numerator = num.empty() ? Polynomial{scaled.coefficient(0)} : Polynomial::from_highest_first(num);
  if (numerator.degree() > scaled.degree()) throw InputError("num: improper transfer function");
  return {std::move(scaled), std::move(numerator)};
}

}  // namespace ctrlsweep
