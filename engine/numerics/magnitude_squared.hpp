#pragma once
// |p(jw)|^2 of a real polynomial p as a polynomial in x = w^2: the numerator and
// denominator of |G(jw)|^2 for the frequency metrics, and one Graeffe root squaring for
// the separated real roots (for real roots -r_i of p it is, up to c_n^2, prod (x + r_i^2)).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

// |p(jw)|^2 as a polynomial in x = w^2.
Polynomial magnitude_squared(const Polynomial& p);
// The same on coefficients lowest power first, into `x` (as many coefficients as `c`);
// with `bound`, each coefficient's sum taken over the terms' absolute values (the scale of
// its rounding). For real roots -r_i of p they are, up to the factor c_n^2, the
// coefficients of prod (x + r_i^2): one Graeffe root squaring.
// (Inline: the frequency metrics call it four times per point.)
// p(jw) p(-jw) = sum_{i,j} c_i c_j j^i (-j)^j w^{i+j}: odd i + j cancel, and the
// coefficient of x^k = w^{2k} is (-1)^k sum_{i + j = 2k} (-1)^j c_i c_j.
inline void magnitude_squared_into(std::span<const double> c, bool bound, std::span<double> x) {
  const int n = static_cast<int>(c.size()) - 1;
  for (int k = 0; k <= n; ++k) {
    double sum = 0.0;
    for (int i = std::max(0, 2 * k - n); i <= std::min(2 * k, n); ++i) {
      const double term = c[static_cast<std::size_t>(i)] * c[static_cast<std::size_t>(2 * k - i)];
      sum += bound ? std::abs(term) : ((2 * k - i) % 2 == 0 ? term : -term);
    }
    x[static_cast<std::size_t>(k)] = bound || k % 2 == 0 ? sum : -sum;
  }
}

}  // namespace ctrlsweep
