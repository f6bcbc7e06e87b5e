#include "engine/design/characteristic_ratios.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {

CoefficientRatios coefficient_ratios(const Polynomial& p) {
  const Polynomial& q = p;  // degree() and coefficient() read past stored leading zeros
  const int n = q.degree();
  if (n < 1) throw InputError("coefficient ratios need a polynomial of degree >= 1");
  for (int i = 0; i <= n; ++i) {
    if (!(q.coefficient(i) > 0.0)) {
      throw InputError(fmt::format("coefficient ratios need positive coefficients; a_{} = {}", i,
                                   q.coefficient(i)));
    }
  }
  CoefficientRatios ratios;
  ratios.beta.reserve(static_cast<std::size_t>(n));
  ratios.alpha.reserve(static_cast<std::size_t>(n - 1));
  ratios.tau = q.coefficient(1) / q.coefficient(0);
  for (int i = 0; i < n; ++i) ratios.beta.push_back(q.coefficient(i) / q.coefficient(i + 1));
  for (int i = 1; i < n; ++i) {
    ratios.alpha.push_back(q.coefficient(i) * q.coefficient(i) /
                           (q.coefficient(i - 1) * q.coefficient(i + 1)));
  }
  return ratios;
}

Polynomial polynomial_from_ratios(double a0, double tau, const std::vector<double>& alpha) {
  if (!(a0 > 0.0) || !(tau > 0.0)) {
    throw InputError(fmt::format("a0 and tau must be positive (a0 = {}, tau = {})", a0, tau));
  }
  for (std::size_t j = 0; j < alpha.size(); ++j) {
    if (!(alpha[j] > 0.0) || !std::isfinite(alpha[j])) {
      throw InputError(fmt::format("alpha_{} must be positive and finite, got {}", j + 1, alpha[j]));
    }
  }
  const int n = static_cast<int>(alpha.size()) + 1;
  std::vector<double> a(n + 1);
  a[0] = a0;
  a[1] = a0 * tau;
  // Recurrence equivalent to the closed form: beta_i = beta_{i-1} alpha_i, a_{i+1} = a_i / beta_i.
  double beta = 1.0 / tau;  // beta_0 = a0/a1
  for (int i = 1; i < n; ++i) {
    beta *= alpha[i - 1];
    a[i + 1] = a[i] / beta;
  }
  return Polynomial(a);
}

LipatovSokolovTest lipatov_sokolov(const std::vector<double>& alpha) {
  LipatovSokolovTest test;
  test.min_adjacent_product = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < alpha.size(); ++i) {
    test.min_adjacent_product = std::min(test.min_adjacent_product, alpha[i] * alpha[i + 1]);
  }
  test.stability_condition_holds = test.min_adjacent_product >= kLipatovSokolovStableProduct;
  test.instability_condition_holds = test.min_adjacent_product <= 1.0;
  test.stability_corollary_holds = true;
  for (double a : alpha) test.stability_corollary_holds &= a >= kLipatovSokolovCorollaryRatio;
  return test;
}

}  // namespace ctrlsweep
