#include "frequency_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctrlsweep {
namespace {

// p(w s) for a frequency normalisation w.
Polynomial rescaled(const Polynomial& p, double w) {
  std::vector<double> c = p.coefficients();
  double factor = 1.0;
  for (double& ci : c) {
    ci *= factor;
    factor *= w;
  }
  return Polynomial(c);
}

template <typename F>
double bisect_log(F f, double lo, double hi) {
  const bool lo_negative = f(lo) < 0.0;
  for (int i = 0; i < 100 && hi / lo > 1.0 + 1e-14; ++i) {
    const double mid = std::sqrt(lo * hi);
    if ((f(mid) < 0.0) == lo_negative) lo = mid;
    else hi = mid;
  }
  return std::sqrt(lo * hi);
}

// |p(jw)|^2 in x = w^2; with `bound`, the same sums taken over absolute values, which
// bounds the size of what cancelled in each coefficient (the scale of its rounding).
Polynomial magnitude_squared_impl(const Polynomial& p, bool bound) {
  // p(jw) = E(w) + j O(w) with real E, O; |p|^2 = E^2 + O^2 has only even powers of w.
  const auto& c = p.coefficients();
  std::vector<double> even(c.size(), 0.0), odd(c.size(), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double sign = bound ? 1.0 : (((i / 2) % 2 == 0) ? 1.0 : -1.0);  // j^i = +-1, +-j
    (i % 2 == 0 ? even : odd)[i] = sign * (bound ? std::abs(c[i]) : c[i]);
  }
  const Polynomial e(even), o(odd);
  const Polynomial w_poly = e * e + o * o;
  std::vector<double> x((w_poly.coefficients().size() + 1) / 2, 0.0);
  for (std::size_t i = 0; i < w_poly.coefficients().size(); i += 2) x[i / 2] = w_poly.coefficients()[i];
  return Polynomial(x);
}

}  // namespace

Polynomial magnitude_squared(const Polynomial& p) { return magnitude_squared_impl(p, false); }

FrequencyMetrics frequency_metrics(const TransferFunction& tf,
                                   const std::vector<std::complex<double>>& poles,
                                   const FrequencyMetricsOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  FrequencyMetrics m;
  const Polynomial& den = tf.denominator();
  const int n = den.degree();
  const double w_scale =
      n > 0 ? std::pow(std::abs(den.coefficient(0) / den.leading_coefficient()), 1.0 / n) : 1.0;
  const double scale = (w_scale > 0.0 && std::isfinite(w_scale)) ? w_scale : 1.0;
  const Polynomial num_x = magnitude_squared(rescaled(tf.numerator(), scale));
  const Polynomial den_x = magnitude_squared(rescaled(den, scale));
  const Polynomial num_dx = num_x.derivative(), den_dx = den_x.derivative();
  const Polynomial num_bound = magnitude_squared_impl(rescaled(tf.numerator(), scale), true);
  const Polynomial den_bound = magnitude_squared_impl(rescaled(den, scale), true);
  const Polynomial num_dbound = num_bound.derivative(), den_dbound = den_bound.derivative();
  const auto gain2 = [&](double x) { return num_x(x) / den_x(x); };
  // Sign of d|G|^2/dx = (N'D - ND')/D^2, zero inside a dead zone scaled by the rounding
  // bound of the cancelled coefficients (exact maximally flat responses stay monotone).
  const auto slope_sign = [&](double x) {
    const double s = num_dx(x) * den_x(x) - num_x(x) * den_dx(x);
    const double noise = num_dbound(x) * den_bound(x) + num_bound(x) * den_dbound(x);
    return std::abs(s) <= 1e-12 * noise ? 0.0 : s;
  };

  double lo_w = std::numeric_limits<double>::infinity(), hi_w = 0.0;
  for (const auto& p : poles) {
    lo_w = std::min(lo_w, std::abs(p) / scale);
    hi_w = std::max(hi_w, std::abs(p) / scale);
  }
  if (!(lo_w > 0.0) || !std::isfinite(lo_w)) lo_w = 1.0;
  if (!(hi_w > 0.0)) hi_w = 1.0;
  const double x_lo = std::pow(lo_w * std::pow(10.0, -options.decades_beyond_poles), 2.0);
  const double x_hi = std::pow(hi_w * std::pow(10.0, options.decades_beyond_poles), 2.0);
  const int points = std::max(
      16, static_cast<int>(std::ceil(options.points_per_decade * std::log10(x_hi / x_lo) / 2.0)));
  std::vector<double> grid(points + 1);
  for (int i = 0; i <= points; ++i) grid[i] = x_lo * std::pow(x_hi / x_lo, static_cast<double>(i) / points);

  const double g0 = gain2(0.0);
  // Monotone: no grid point with a positive slope.
  for (double x : grid) m.monotone_magnitude &= !(slope_sign(x) > 0.0);

  if (!(g0 > 0.0) || !std::isfinite(g0)) {
    m.bandwidth = m.resonant_peak_db = m.resonant_frequency = kNaN;
    return m;
  }
  // Resonant peak: the best interior maximum (slope + -> -) against w = 0.
  double best_x = 0.0, best_gain = g0;
  for (int i = 0; i < points; ++i) {
    if (slope_sign(grid[i]) > 0.0 && slope_sign(grid[i + 1]) <= 0.0) {
      const double x = bisect_log([&](double v) { return -slope_sign(v); }, grid[i], grid[i + 1]);
      if (gain2(x) > best_gain) {
        best_gain = gain2(x);
        best_x = x;
      }
    }
  }
  m.resonant_peak_db = 10.0 * std::log10(best_gain / g0);
  m.resonant_frequency = std::sqrt(best_x) * scale;
  // Bandwidth: first drop below half power.
  const auto below_half = [&](double x) { return gain2(x) - 0.5 * g0; };
  m.bandwidth = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= points; ++i) {
    if (below_half(grid[i]) < 0.0) {
      const double lo = i == 0 ? x_lo * 1e-6 : grid[i - 1];
      m.bandwidth = std::sqrt(bisect_log(below_half, lo, grid[i])) * scale;
      break;
    }
  }
  return m;
}

}  // namespace ctrlsweep
