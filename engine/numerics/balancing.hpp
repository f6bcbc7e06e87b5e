#pragma once
// Parlett-Reinsch balancing by powers of two: a diagonal similarity D^{-1} A D that makes
// each row and column of A comparable in norm. Exact (the scalings are powers of two),
// and it keeps eigenvalue and matrix-exponential computations accurate on matrices
// whose entries span many decades (companion matrices, canonical realisations of
// k-scaled polynomials). Header-only so that fixed-capacity matrices stay on the stack.

#include <cmath>

namespace ctrlsweep {

// Replaces `a` (square) by D^{-1} A D; multiplies scale[i] by D_ii when `scale` is given
// (length a.rows(), initialised by the caller, e.g. to ones).
template <typename Matrix, typename Vector>
void balance_by_powers_of_two(Matrix& a, Vector* scale) {
  constexpr double kRadix = 2.0;
  const auto n = a.rows();
  bool converged = false;
  for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
    converged = true;
    for (decltype(a.rows()) i = 0; i < n; ++i) {
      double column_norm = 0.0, row_norm = 0.0;
      for (decltype(a.rows()) j = 0; j < n; ++j) {
        if (j == i) continue;
        column_norm += std::abs(a(j, i));
        row_norm += std::abs(a(i, j));
      }
      // A zero or non-finite norm has no power of two that balances it (an infinite column
      // norm would be halved forever).
      if (column_norm == 0.0 || row_norm == 0.0 || !std::isfinite(column_norm) || !std::isfinite(row_norm)) continue;
      double factor = 1.0;
      const double total = column_norm + row_norm;
      while (column_norm < row_norm / kRadix) {
        column_norm *= kRadix;
        row_norm /= kRadix;
        factor *= kRadix;
      }
      while (column_norm >= row_norm * kRadix) {
        column_norm /= kRadix;
        row_norm *= kRadix;
        factor /= kRadix;
      }
      if (column_norm + row_norm < 0.95 * total) {
        converged = false;
        if (scale != nullptr) (*scale)[i] *= factor;
        // The reciprocal of a power of two is exact (the quotients bit for bit) unless it
        // overflows, for factors below 2^-1023.
        // The reciprocal of a power of two is exact (the quotients bit for bit); below
        // 2^-1022 it would overflow, and the quotients are taken instead.
        a.row(i) *= factor >= 0x1p-1022 ? 1.0 / factor : 1.0;
        if (factor < 0x1p-1022) a.row(i) /= factor;
        a.col(i) *= factor;
      }
    }
  }
}

}  // namespace ctrlsweep
