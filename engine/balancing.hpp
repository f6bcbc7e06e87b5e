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
      if (column_norm == 0.0 || row_norm == 0.0) continue;
      double factor = 1.0;
      const double total = column_norm + row_norm;
      // The loops below move one power of two per turn; norms decades apart (k-scaled
      // companion matrices) are first moved most of the way at once. Exactly the turns
      // the loops would take: each turn j < jump passes its test (c 2^(2j+1) < r, or the
      // mirror), as the exponents show, and the scalings are exact while nothing leaves
      // the normal range (checked, else the loops do it all).
      const auto jump_towards = [&](double& small, double& large, double direction) {
        if (!std::isfinite(small) || !std::isfinite(large)) return;
        const int gap = std::ilogb(large) - std::ilogb(small);
        if (gap <= 3) return;
        const int jump = (gap - 2) / 2;
        if (std::ilogb(small) + jump > 1000 || std::ilogb(large) - jump < -1000) return;
        small = std::ldexp(small, jump);
        large = std::ldexp(large, -jump);
        factor = std::ldexp(1.0, direction > 0.0 ? jump : -jump);
      };
      if (column_norm < row_norm) {
        jump_towards(column_norm, row_norm, 1.0);
      } else {
        jump_towards(row_norm, column_norm, -1.0);
      }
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
        a.row(i) /= factor;
        a.col(i) *= factor;
      }
    }
  }
}

}  // namespace ctrlsweep
