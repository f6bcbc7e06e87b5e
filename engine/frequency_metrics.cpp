#include "frequency_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "real_roots.hpp"

namespace ctrlsweep {
namespace {

// Coefficients of p(w s) for a frequency normalisation w.
std::vector<double> rescaled(const Polynomial& p, double w) {
  std::vector<double> c = p.coefficients();
  double factor = 1.0;
  for (double& ci : c) {
    ci *= factor;
    factor *= w;
  }
  return c;
}

// |p(jw)|^2 in x = w^2; with `bound`, the same sums taken over absolute values, which
// bounds the size of what cancelled in each coefficient (the scale of its rounding).
// p(jw) p(-jw) = sum_{i,j} c_i c_j j^i (-j)^j w^{i+j}: odd i + j cancel, and the
// coefficient of x^k = w^{2k} is (-1)^k sum_{i + j = 2k} (-1)^j c_i c_j.
Polynomial magnitude_squared_impl(const std::vector<double>& c, bool bound) {
  const int n = static_cast<int>(c.size()) - 1;
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0);
  for (int k = 0; k <= n; ++k) {
    double sum = 0.0;
    for (int i = std::max(0, 2 * k - n); i <= std::min(2 * k, n); ++i) {
      const double term = c[i] * c[2 * k - i];
      sum += bound ? std::abs(term) : ((2 * k - i) % 2 == 0 ? term : -term);
    }
    x[k] = bound || k % 2 == 0 ? sum : -sum;
  }
  return Polynomial(std::move(x));
}

}  // namespace

Polynomial magnitude_squared(const Polynomial& p) { return magnitude_squared_impl(p.coefficients(), false); }

FrequencyMetrics frequency_metrics(const TransferFunction& tf, const FrequencyMetricsOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  FrequencyMetrics m;
  const Polynomial& den = tf.denominator();
  const int n = den.degree();
  const double w_scale =
      n > 0 ? std::pow(std::abs(den.coefficient(0) / den.leading_coefficient()), 1.0 / n) : 1.0;
  const double scale = (w_scale > 0.0 && std::isfinite(w_scale)) ? w_scale : 1.0;
  const std::vector<double> num_scaled = rescaled(tf.numerator(), scale);
  const std::vector<double> den_scaled = rescaled(den, scale);
  const Polynomial num_x = magnitude_squared_impl(num_scaled, false);
  const Polynomial den_x = magnitude_squared_impl(den_scaled, false);
  const Polynomial num_dx = num_x.derivative(), den_dx = den_x.derivative();
  const Polynomial num_bound = magnitude_squared_impl(num_scaled, true);
  const Polynomial den_bound = magnitude_squared_impl(den_scaled, true);
  const Polynomial num_dbound = num_bound.derivative(), den_dbound = den_bound.derivative();
  const auto gain2 = [&](double x) { return num_x(x) / den_x(x); };
  // Sign of d|G|^2/dx = (N'D - ND')/D^2, zero inside a dead zone scaled by the rounding
  // bound of the cancelled coefficients (exact maximally flat responses stay monotone).
  const auto slope_sign = [&](double x) {
    const double s = num_dx(x) * den_x(x) - num_x(x) * den_dx(x);
    const double noise = num_dbound(x) * den_bound(x) + num_bound(x) * den_dbound(x);
    return std::abs(s) <= 1e-12 * noise ? 0.0 : s;
  };

  const Polynomial slope_numerator = num_dx * den_x - num_x * den_dx;
  const std::vector<double> critical =
      slope_numerator.degree() >= 1
          ? real_roots_in(slope_numerator, 0.0, root_magnitude_bound(slope_numerator))
          : std::vector<double>{};
  // One test point inside each interval between consecutive critical points (the slope
  // numerator keeps its sign there) and one beyond the last.
  std::vector<double> tests;
  tests.reserve(critical.size() + 1);
  if (critical.empty()) {
    tests.push_back(1.0);
  } else {
    tests.push_back(0.5 * critical.front());
    for (std::size_t i = 0; i + 1 < critical.size(); ++i) tests.push_back(std::sqrt(critical[i] * critical[i + 1]));
    tests.push_back(2.0 * critical.back());
  }
  std::vector<double> signs(tests.size());
  for (std::size_t i = 0; i < tests.size(); ++i) {
    signs[i] = slope_sign(tests[i]);
    m.monotone_magnitude &= !(signs[i] > 0.0);
  }

  const double g0 = gain2(0.0);
  if (!(g0 > 0.0) || !std::isfinite(g0)) {
    m.bandwidth = m.resonant_peak_db = m.resonant_frequency = kNaN;
    return m;
  }
  // Resonant peak: the best interior maximum (slope + -> -) against w = 0.
  double best_x = 0.0, best_gain = g0;
  for (std::size_t i = 0; i < critical.size(); ++i) {
    if (signs[i] > 0.0 && !(signs[i + 1] > 0.0) && gain2(critical[i]) > best_gain) {
      best_gain = gain2(critical[i]);
      best_x = critical[i];
    }
  }
  m.resonant_peak_db = 10.0 * std::log10(best_gain / g0);
  m.resonant_frequency = std::sqrt(best_x) * scale;
  // Bandwidth: the first root of N - level g0 D where the gain drops below the level
  // (B(0) = (1 - level) N(0) > 0; a root without a sign change is a touch, not a drop).
  const Polynomial drop = num_x - den_x * (options.bandwidth_level * g0);
  m.bandwidth = std::numeric_limits<double>::infinity();
  if (drop.degree() >= 1) {
    const std::vector<double> crossings = real_roots_in(drop, 0.0, root_magnitude_bound(drop));
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      const double after = i + 1 < crossings.size() ? std::sqrt(crossings[i] * crossings[i + 1])
                                                    : 2.0 * crossings[i];
      if (drop(after) < 0.0) {
        m.bandwidth = std::sqrt(crossings[i]) * scale;
        break;
      }
    }
  }
  return m;
}

}  // namespace ctrlsweep
