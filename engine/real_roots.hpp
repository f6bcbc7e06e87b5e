#pragma once
// Real roots of a real polynomial inside an open interval, to full precision.
//
// The interval is split at the real roots of p' (found the same way, down the chain of
// derivatives to a linear one); p is monotone on each piece, so a sign change between
// the ends of a piece brackets exactly one root, solved by safeguarded Newton (bisection
// in log scale across decades). Exact: no sampling grid, nothing between two samples can
// be missed. A root without a sign change (even multiplicity) is reported only where p
// vanishes exactly at a piece end. Cost ~ degree^3 evaluations at worst.

#include <vector>

#include "polynomial.hpp"

namespace ctrlsweep {

// Ascending roots of p in (lo, hi); lo < hi finite. The zero polynomial throws InputError.
std::vector<double> real_roots_in(const Polynomial& p, double lo, double hi);

// A bound B with every root z of p satisfying |z| < B (Fujiwara's bound, doubled margin
// free). Requires degree >= 1.
double root_magnitude_bound(const Polynomial& p);

}  // namespace ctrlsweep
