#pragma once
// Polishing of the roots of a real polynomial that an eigenvalue iteration found, so that
// each is as accurate as its condition allows.
//
// A root z is as good as rounded coefficients permit when its backward error
//   |p(z)| / sum_k |c_k| |z|^k
// is a few ulps times the degree: z is then an exact root of a polynomial whose
// coefficients differ from p's by that relative amount. The companion-matrix QR is
// backward stable for the matrix, not always for the coefficients (a CDM polynomial of
// order 20 had roots 700 times less accurate than their condition allows). Where any root
// exceeds kAcceptedBackwardError, the whole set takes Aberth-Ehrlich steps on p itself,
//   z_i <- z_i - w_i / (1 - w_i sum_{j != i} 1 / (z_i - z_j)),   w_i = p(z_i) / p'(z_i),
// (Newton deflated by the other roots: cubic for simple roots, and a root in a cluster is
// kept apart from its neighbours instead of joining one) while any backward error falls,
// for at most kMaxRounds rounds; each root keeps a step only where its own backward error
// falls, and only a step far inside its distance to the other roots (kIsolation): within
// a cluster the roots are uncertain to the cluster's width whatever their backward errors
// say, and the clustered step response (engine/transient) treats the cluster as a whole.
// Real roots stay real and conjugate pairs conjugate. Roots whose backward errors are all
// within the bound are returned untouched.

#include <complex>
#include <span>

namespace ctrlsweep {

// Backward error above which a root is polished, in units of the degree times the
// machine epsilon.
inline constexpr double kAcceptedBackwardError = 1.0;
inline constexpr int kMaxRounds = 8;
// A root takes a step only while the step is below this share of its distance to the
// nearest other root (a cluster's roots are left as the QR found them).
inline constexpr double kIsolation = 0.01;

// `coefficients`: lowest power first, nonzero leading and constant coefficients. `roots`:
// all of its roots (conjugate pairs complete), polished in place.
void polish_roots(std::span<const double> coefficients, std::span<std::complex<double>> roots);

// |p(z)| / sum |c_k| |z|^k (0 where p(z) = 0).
double root_backward_error(std::span<const double> coefficients, std::complex<double> z);

}  // namespace ctrlsweep
