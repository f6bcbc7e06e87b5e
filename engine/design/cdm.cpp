#include "engine/design/cdm.hpp"

#include <limits>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/design/characteristic_ratios.hpp"

namespace ctrlsweep {

std::vector<double> cdm_standard_indices(int order) {
  if (order < 2) throw InputError(fmt::format("CDM needs order >= 2, got {}", order));
  std::vector<double> gamma(order - 1, 2.0);
  gamma[0] = 2.5;
  return gamma;
}

std::vector<double> cdm_stability_limits(const std::vector<double>& gamma) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> limits(gamma.size());
  for (std::size_t i = 0; i < gamma.size(); ++i) {
    const double previous = i == 0 ? inf : gamma[i - 1];
    const double next = i + 1 == gamma.size() ? inf : gamma[i + 1];
    limits[i] = 1.0 / next + 1.0 / previous;
  }
  return limits;
}

Polynomial cdm_polynomial(const CdmDesignOptions& options) {
  std::vector<double> gamma =
      options.gamma.empty() ? cdm_standard_indices(options.order) : options.gamma;
  if (options.order < 2) throw InputError(fmt::format("CDM needs order >= 2, got {}", options.order));
  if (static_cast<int>(gamma.size()) != options.order - 1) {
    throw InputError(fmt::format("CDM of order {} needs {} stability indices, got {}",
                                 options.order, options.order - 1, gamma.size()));
  }
  return polynomial_from_ratios(1.0, options.tau, gamma).monic();
}

}  // namespace ctrlsweep
