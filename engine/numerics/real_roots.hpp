#pragma once
// Real roots of a real polynomial inside an open interval, to full precision.
//
// The interval is split at the real roots of p' (found the same way, down the chain of
// derivatives to a linear one); p is monotone on each piece, so a sign change between
// the ends of a piece brackets exactly one root, solved by safeguarded Newton (bisection
// in log scale across decades). Exact: no sampling grid, nothing between two samples can
// be missed. A root without a sign change (even multiplicity) is reported only where p
// vanishes exactly at a piece end. Newton starts from a model of p on its piece (a cubic
// with zero slope at two turning points, a parabola at one); the roots of the
// derivatives, which only split the pieces, stop at a Newton step of 1e-6 relative (then
// ~1e-12 from the root), the roots asked for at full precision. Cost ~ degree^3 evaluations at worst.
//
// Two forms with one algorithm: on a Polynomial (allocates its result), and on a span of
// coefficients with caller-provided memory (allocates nothing; the frequency metrics of
// every sweep point use it).

#include <cstddef>
#include <span>
#include <vector>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

// Ascending roots of p in (lo, hi); lo < hi finite. The zero polynomial throws InputError.
std::vector<double> real_roots_in(const Polynomial& p, double lo, double hi);

// The same on coefficients lowest power first (exact zeros above the degree are skipped,
// as Polynomial::degree() does). `scratch` holds at least
// real_roots_scratch_size(coefficients.size() - 1) doubles and `roots` at least
// coefficients.size() - 1; the roots land ascending at the front of `roots` and their
// count is returned.
std::size_t real_roots_scratch_size(std::size_t stored_degree);
std::size_t real_roots_in(std::span<const double> coefficients, double lo, double hi, std::span<double> scratch,
                          std::span<double> roots);

// Which roots the span form returns, for a caller that needs fewer: the stationary points
// of R = P/Q where it falls (the roots at which P'Q - PQ' turns from + to -, the maxima of R),
// each to the step at which R's value is already exact.
struct RealRootsOptions {
  // +1: only roots where p rises through 0 (- to + as x grows); -1: only where it falls;
  // 0: every root. A zero that p only touches, reached exactly at a piece end (an even
  // multiplicity, x^2 at 0 included), is returned either way.
  int crossing = 0;
  // Newton's last step, relative to x, below which a root is returned; the default is
  // full precision (2 eps). Applies to the roots returned; the derivatives' roots stop at
  // 1e-6 whatever it is.
  double tolerance = 2.0 * 2.220446049250313e-16;
};
std::size_t real_roots_in(std::span<const double> coefficients, double lo, double hi, std::span<double> scratch,
                          std::span<double> roots, const RealRootsOptions& options);

// The root of c (lowest power first, c' = dc) in [a, b], 0 <= a < b, where c(a) = fa and
// c(b) are nonzero and of opposite signs and the bracket holds exactly one root (as each
// piece of real_roots_in does): the safeguarded Newton above, to ~4 eps relative, from
// `start` where it lies inside (a, b) (an estimate of the root), else from the bracket's
// (geometric) midpoint.
double root_in_bracket(std::span<const double> c, std::span<const double> dc, double a, double b, double fa,
                       double start);

// A bound B with every root z of p satisfying |z| < B (Fujiwara's bound, doubled margin
// free). Requires degree >= 1 (InputError otherwise); the span form reads coefficients
// lowest power first, exact zeros above the degree skipped.
double root_magnitude_bound(const Polynomial& p);
double root_magnitude_bound(std::span<const double> coefficients);

// The degree of coefficients lowest power first, exact zeros above it skipped (as
// Polynomial::degree()); 0 for a constant or the zero polynomial.
int trimmed_degree(std::span<const double> coefficients);

// p' into `out` (at least coefficients.size() - 1 doubles; coefficients.size() >= 2), lowest
// power first, as Polynomial::derivative.
inline void derivative_lowest_first(std::span<const double> coefficients, std::span<double> out) {
  for (std::size_t i = 1; i < coefficients.size(); ++i) out[i - 1] = coefficients[i] * static_cast<double>(i);
}

// p(x) by Horner's rule from the highest stored coefficient (as Polynomial::operator()).
inline double evaluate_lowest_first(std::span<const double> coefficients, double x) {
  double value = 0.0;
  for (auto it = coefficients.rbegin(); it != coefficients.rend(); ++it) value = value * x + *it;
  return value;
}

}  // namespace ctrlsweep
