#pragma once
// Naslin's characteristic ratios and pulsatances of P(s) = sum a_i s^i.
//
//   alpha_i = a_i^2 / (a_{i-1} a_{i+1}),  i = 1..n-1   (CDM calls these gamma_i)
//   beta_i  = a_i / a_{i+1},              i = 0..n-1   (alpha_i = beta_i / beta_{i-1})
//   tau     = a_1 / a_0                                 (generalized time constant)
//
// Vectors returned here are indexed so that element j holds the quantity with the
// spec's index: alpha()[0] is alpha_1, beta()[0] is beta_0. All functions require
// positive coefficients (the ratios are defined for Hurwitz-sign polynomials) and throw
// InputError otherwise.

#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

struct CoefficientRatios {
  std::vector<double> alpha;  // alpha_1 .. alpha_{n-1}
  std::vector<double> beta;   // beta_0 .. beta_{n-1}
  double tau = 0.0;           // a_1 / a_0
};

CoefficientRatios coefficient_ratios(const Polynomial& p);

// Inverse map: a_0, a_1 = a_0 tau, a_i = a_0 tau^i / prod_{j=1}^{i-1} alpha_{i-j}^j.
// alpha holds alpha_1..alpha_{n-1}; the result has degree alpha.size() + 1.
Polynomial polynomial_from_ratios(double a0, double tau, const std::vector<double>& alpha);

// Lipatov-Sokolov sufficient conditions, as commonly quoted. These are
// sufficient tests only: the verdict on stability always comes from the roots.
struct LipatovSokolovTest {
  // alpha_i alpha_{i+1} >= 2.1479 for all i = 1..n-2 (vacuously true for n <= 2).
  bool stability_condition_holds = false;
  // Corollary form: every alpha_i >= 1.4656 (the real root of x^3 = x^2 + 1).
  bool stability_corollary_holds = false;
  // alpha_i alpha_{i+1} <= 1 for some i: sufficient for instability.
  bool instability_condition_holds = false;
  double min_adjacent_product = 0.0;  // min_i alpha_i alpha_{i+1} (infinity for n <= 2)
};

inline constexpr double kLipatovSokolovStableProduct = 2.1479;
inline constexpr double kLipatovSokolovCorollaryRatio = 1.4656;

LipatovSokolovTest lipatov_sokolov(const std::vector<double>& alpha);

}  // namespace ctrlsweep
