#pragma once
// |p(jw)|^2 of a real polynomial p as a polynomial in x = w^2: the numerator and
// denominator of |G(jw)|^2 for the frequency metrics, and one Graeffe root squaring for
// the separated real roots (for real roots -r_i of p it is, up to c_n^2, prod (x + r_i^2)).

#include <span>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

// |p(jw)|^2 as a polynomial in x = w^2.
Polynomial magnitude_squared(const Polynomial& p);
// The same on coefficients lowest power first, into `x` (as many coefficients as `c`);
// with `bound`, each coefficient's sum taken over the terms' absolute values (the scale of
// its rounding). For real roots -r_i of p they are, up to the factor c_n^2, the
// coefficients of prod (x + r_i^2): one Graeffe root squaring.
void magnitude_squared_into(std::span<const double> c, bool bound, std::span<double> x);

}  // namespace ctrlsweep
