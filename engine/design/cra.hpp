#pragma once
// Characteristic ratio assignment (Kim, Keel & Bhattacharyya 2002) as used in the CRA
// paper: alpha_1 = alpha, alpha_k = (sin(k pi/n) + sin(pi/n)) / (2 sin(k pi/n))
// * alpha for k = 2..n-1.

#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

struct CraDesignOptions {
  int order = 4;
  double alpha = 2.45;
  double tau = 1.0;
};

// alpha_1..alpha_{n-1}. Throws InputError for order < 2 or alpha <= 0.
std::vector<double> cra_ratios(int order, double alpha);

// Target polynomial rebuilt with a_0 = 1 (so a_1 = tau), highest coefficient as it falls:
// order 4, alpha 2.45, tau 1 gives 0.0063 s^4 + 0.0797 s^3 + 0.4082 s^2 + s + 1.
Polynomial cra_polynomial(const CraDesignOptions& options);

}  // namespace ctrlsweep
