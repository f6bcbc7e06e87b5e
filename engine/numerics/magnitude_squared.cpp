#include "engine/numerics/magnitude_squared.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace ctrlsweep {

// p(jw) p(-jw) = sum_{i,j} c_i c_j j^i (-j)^j w^{i+j}: odd i + j cancel, and the
// coefficient of x^k = w^{2k} is (-1)^k sum_{i + j = 2k} (-1)^j c_i c_j.
void magnitude_squared_into(std::span<const double> c, bool bound, std::span<double> x) {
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

Polynomial magnitude_squared(const Polynomial& p) {
  std::vector<double> x(p.coefficients().size());
  magnitude_squared_into(p.coefficients(), false, x);
  return Polynomial(std::move(x));
}

}  // namespace ctrlsweep
