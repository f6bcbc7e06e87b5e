#include "engine/design/k_scaling.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

void require_positive_k(double k) {
  if (!(k > 0.0) || !std::isfinite(k)) {
    throw InputError(fmt::format("scaling factor k must be positive and finite, got {}", k));
  }
}

// a'_i = k^{exponent(i)} a_i on the monic form of p.
template <typename Exponent>
Polynomial scale_coefficients(const Polynomial& p, double k, Exponent exponent) {
  require_positive_k(k);
  if (p.is_zero()) throw InputError("cannot normalise the zero polynomial");
  // On the monic form, its coefficients divided as Polynomial::monic() divides them (no copy).
  const int n = p.degree();
  const double lead = p.leading_coefficient();
  std::vector<double> a(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) a[i] = p.coefficient(i) / lead * std::pow(k, exponent(n, i));
  return Polynomial(std::move(a));
}

}  // namespace

KScaling parse_k_scaling(std::string_view name) {
  if (name == "pulsatance") return KScaling::kPulsatance;
  if (name == "ratio") return KScaling::kRatio;
  throw InputError(unknown_name("scaling", name, {"ratio", "pulsatance"}));
}

std::string_view to_string(KScaling scaling) {
  return scaling == KScaling::kPulsatance ? "pulsatance" : "ratio";
}

Polynomial scale_pulsatances(const Polynomial& p, double k) {
  return scale_coefficients(p, k, [](int n, int i) { return static_cast<double>(n - i); });
}

Polynomial scale_ratios(const Polynomial& p, double k) {
  return scale_coefficients(p, k, [](int n, int i) {
    return static_cast<double>(n * (n - 1) / 2 - i * (i - 1) / 2);
  });
}

Polynomial apply_k_scaling(const Polynomial& p, double k, KScaling scaling) {
  return scaling == KScaling::kPulsatance ? scale_pulsatances(p, k) : scale_ratios(p, k);
}

}  // namespace ctrlsweep
