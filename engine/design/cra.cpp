#include "engine/design/cra.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/design/characteristic_ratios.hpp"

namespace ctrlsweep {

std::vector<double> cra_ratios(int order, double alpha) {
  if (order < 2) throw InputError(fmt::format("CRA needs order >= 2, got {}", order));
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    throw InputError(fmt::format("CRA alpha must be positive and finite, got {}", alpha));
  }
  const double n = order;
  std::vector<double> ratios(order - 1);
  ratios[0] = alpha;
  for (int k = 2; k < order; ++k) {
    const double sk = std::sin(k * std::numbers::pi / n);
    ratios[k - 1] = (sk + std::sin(std::numbers::pi / n)) / (2.0 * sk) * alpha;
  }
  return ratios;
}

Polynomial cra_polynomial(const CraDesignOptions& options) {
  return polynomial_from_ratios(1.0, options.tau, cra_ratios(options.order, options.alpha));
}

}  // namespace ctrlsweep
