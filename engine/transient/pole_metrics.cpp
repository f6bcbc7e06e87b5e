#include "engine/transient/pole_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/numerics/complex_magnitude.hpp"

namespace ctrlsweep {

PoleMetrics pole_metrics(const std::vector<std::complex<double>>& poles) {
  PoleMetrics m;
  m.max_real_part = -std::numeric_limits<double>::infinity();
  for (const auto& p : poles) {
    m.max_real_part = std::max(m.max_real_part, p.real());
    const double natural_frequency = magnitude(p);
    m.max_natural_frequency = std::max(m.max_natural_frequency, natural_frequency);
    const double zeta = natural_frequency > 0.0 ? -p.real() / natural_frequency : 0.0;
    m.min_damping_ratio = std::min(m.min_damping_ratio, zeta);
  }
  m.stable = !poles.empty() && m.max_real_part < 0.0;
  if (poles.empty()) m.max_real_part = std::numeric_limits<double>::quiet_NaN();
  return m;
}

}  // namespace ctrlsweep
