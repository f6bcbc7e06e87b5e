#pragma once
// Coefficient diagram method (Manabe): stability indices, stability limits and the
// standard form. The stability index gamma_i is the characteristic ratio
// alpha_i under another name; the functions here share characteristic_ratios.hpp.

#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

// Manabe standard form indices for order n: gamma_1 = 2.5, gamma_i = 2 for i >= 2.
std::vector<double> cdm_standard_indices(int order);

// Stability limits gamma_i* = 1/gamma_{i+1} + 1/gamma_{i-1}, with gamma_0 = gamma_n = inf.
// gamma holds gamma_1..gamma_{n-1}; the result has the same indexing.
std::vector<double> cdm_stability_limits(const std::vector<double>& gamma);

struct CdmDesignOptions {
  int order = 4;
  double tau = 1.0;
  std::vector<double> gamma;  // gamma_1..gamma_{n-1}; empty = standard form
};

// Target polynomial with a_0 = 1 rebuilt from (tau, gamma), returned monic (a_n = 1),
// e.g. order 4, tau 1: s^4 + 10 s^3 + 50 s^2 + 125 s + 125.
// Throws InputError for order < 2, tau <= 0 or a gamma vector of the wrong length.
Polynomial cdm_polynomial(const CdmDesignOptions& options);

}  // namespace ctrlsweep
