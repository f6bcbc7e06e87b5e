#pragma once
// The `transient` scenario: one closed loop G(s) = a_0 / P(s) per point,
// designed by CRA, CDM, dominant poles, from a base polynomial, or given outright, then
// k-scaled (Theorem 1: pulsatance, Theorem 2: ratio), simulated exactly and measured.
//
// Parameters (see `ctrlsweep scenarios`): design (cra|cdm|dominant|scaled|poly; the
// sweep's methods axis), order, alpha, tau, gamma, poles, base, den, num, scaling, k.
//   cra       Kim-Keel-Bhattacharyya ratios from alpha, then tau
//   cdm       stability indices gamma (default Manabe's standard form), then tau
//   dominant  monic polynomial with the given poles; default -1+-1j, -9, -10, -11, ...
//             (the Pendubot's for order 4)
//   scaled    a base example polynomial (or den), k-scaled
//   poly      den (and optionally num) exactly as given
// Every design is then k-scaled (k = 1: unchanged). The numerator is a_0 of the final
// polynomial (unit DC gain) unless `num` is given (poly only, k = 1). Parameters a design
// does not use are ignored (so one spec can fix tau for cra, cdm and dominant alike);
// they still enter the point key.
// Failure words: `unstable` (a pole in the closed right half-plane; pole columns filled).

#include <memory>

#include "engine/numerics/polynomial.hpp"
#include "engine/scenario/scenario.hpp"

namespace ctrlsweep {

// The largest order n a design (cra, cdm, dominant) accepts from a sweep spec or the
// command line. CRA coefficients grow like alpha^(i (n - i) / 2) (order 70 spans ~1e240),
// and beyond ~20 the designs' poles and responses are conditioned by more than double
// precision resolves; the limit also bounds what one point can cost.
inline constexpr int kMaxDesignOrder = 20;

std::unique_ptr<Scenario> make_transient_scenario();

// The named example polynomials of the CRA paper (ex1_4th, butterworth6, chebyshev7,
// arbitrary5). Throws InputError for any other name.
Polynomial transient_base_polynomial(std::string_view name);

}  // namespace ctrlsweep
