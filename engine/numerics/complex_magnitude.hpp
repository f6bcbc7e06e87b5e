#pragma once
// |z| without a call to hypot where z is real, the common case of a real pole, residue or
// polynomial value in the per-point loops (hypot was ~2 % of a transient point). hypot(x, 0)
// is exactly |x| (also for infinities and NaN), so the result is the same bit for bit.

#include <cmath>
#include <complex>

namespace ctrlsweep {

inline double magnitude(std::complex<double> z) { return z.imag() == 0.0 ? std::abs(z.real()) : std::abs(z); }

}  // namespace ctrlsweep
