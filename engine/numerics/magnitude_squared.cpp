#include "engine/numerics/magnitude_squared.hpp"

#include <vector>

namespace ctrlsweep {

Polynomial magnitude_squared(const Polynomial& p) {
  std::vector<double> x(p.coefficients().size());
  magnitude_squared_into(p.coefficients(), false, x);
  return Polynomial(std::move(x));
}

}  // namespace ctrlsweep
