#pragma once
// The CRA paper's two k-scalings of an all-pole G(s) = a_0 / P(s).
//
// Theorem 1, pulsatance scaling: a'_i = k^{n-i} a_i. Every beta_i is multiplied by k, the
//   alpha_i are kept, and the step response is exactly time-scaled: y'(t) = y(k t).
// Theorem 2, ratio scaling: a'_i = k^{n(n-1)/2 - i(i-1)/2} a_i. Every alpha_i is
//   multiplied by k and beta_0 (hence tau) is kept. The paper claims the overshoot
//   decreases with k; this engine makes no such assumption, the sweeps test it.
//
// Both are defined for k > 0 (InputError otherwise). The result is returned monic
// (a'_n = a_n = 1 after normalising the input), matching the paper's printed forms.

#include <string_view>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

enum class KScaling { kPulsatance, kRatio };

// "pulsatance" | "ratio"; throws InputError naming the value otherwise.
KScaling parse_k_scaling(std::string_view name);
std::string_view to_string(KScaling scaling);

Polynomial scale_pulsatances(const Polynomial& p, double k);
Polynomial scale_ratios(const Polynomial& p, double k);
Polynomial apply_k_scaling(const Polynomial& p, double k, KScaling scaling);

}  // namespace ctrlsweep
