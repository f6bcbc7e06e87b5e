#pragma once
// All roots of a real polynomial whose roots are real, negative and separated by its
// coefficients (the common case of a well-damped design: CRA and k-scaled polynomials with
// large characteristic ratios), found without an eigenvalue iteration -- or a report that
// this polynomial is not such a case, for the companion-matrix QR to handle.
//
// For p(s) = sum c_i s^i with coefficients of one sign, q(x) = p(-x) has its roots at
// x = -s. Its Newton polygon places one root near each quotient e_i = |c_{i-1} / c_i|; where
// these increase strictly, the geometric means of neighbours, with 0 and Fujiwara's bound
// at the ends, are n + 1 break points. When q takes alternating signs there, each of the n
// intervals holds an odd number of roots, so exactly one each (q has degree n): the roots
// are proven real, simple and bracketed, and each is solved to full precision by
// safeguarded Newton (real_roots.hpp). A sign counts only where |q| exceeds the rounding
// bound of its evaluation, so no sign change is an artefact of rounding. Otherwise (complex
// or clustered roots, a coefficient of the other sign or zero, degree < 3 or above
// kSeparatedRootsMaxDegree) nothing is claimed.
//
// Accuracy: each root to the bracket's ~4 eps relative, limited only by the conditioning
// of q there (as any method is); a backward-stable QR gives the same roots to a few ulps.
// Cost: about n^2 multiply-adds per Newton step and ~6 steps per root, against ~12
// double-shift sweeps of the QR for n = 6. Pure function, no allocation.

#include <complex>
#include <span>

namespace ctrlsweep {

// Coefficients lowest power first: c.size() - 1 is the degree n (c[n] != 0 and c[0] != 0
// required, else false). On success writes the n roots (negative reals, ascending) to
// roots[0..n) and returns true; on false, `roots` holds nothing meaningful.
inline constexpr int kSeparatedRootsMaxDegree = 24;
bool separated_real_roots(std::span<const double> c, std::span<std::complex<double>> roots);

}  // namespace ctrlsweep
