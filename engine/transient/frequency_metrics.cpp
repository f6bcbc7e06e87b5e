#include "engine/transient/frequency_metrics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

#include "engine/numerics/magnitude_squared.hpp"
#include "engine/numerics/real_roots.hpp"

namespace ctrlsweep {
namespace {

// Doubles for one call, carved in order: on the stack up to kStackDoubles (any degree a
// sweep meets), on the heap beyond.
class Scratch {
 public:
  explicit Scratch(std::size_t total) : total_(total) {
    if (total > stack_.size()) heap_.resize(total);
    base_ = total > stack_.size() ? heap_.data() : stack_.data();
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::span<double> take(std::size_t n) {
    if (n > total_ - used_) throw std::logic_error("frequency_metrics: scratch block too small");
    const std::span<double> out(base_ + used_, n);
    used_ += n;
    return out;
  }

 private:
  static constexpr std::size_t kStackDoubles = 768;
  std::array<double, kStackDoubles> stack_;
  std::vector<double> heap_;
  double* base_ = nullptr;
  std::size_t total_ = 0;
  std::size_t used_ = 0;
};

// Coefficients of p(w s) for a frequency normalisation w.
void rescale(std::span<const double> p, double w, std::span<double> out) {
  double factor = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    out[i] = p[i] * factor;
    factor *= w;
  }
}

// p' (one coefficient fewer; a constant's derivative is {0}), as Polynomial::derivative.
std::size_t derivative_size(std::size_t size) { return size <= 1 ? 1 : size - 1; }
void derivative_into(std::span<const double> c, std::span<double> out) {
  if (c.size() <= 1) {
    out[0] = 0.0;
    return;
  }
  derivative_lowest_first(c, out);
}

// a b - c d, each product and the difference summed in Polynomial's own order.
void product_difference(std::span<const double> a, std::span<const double> b, std::span<const double> c,
                        std::span<const double> d, std::span<double> out, std::span<double> scratch) {
  const std::size_t ab = a.size() + b.size() - 1, cd = c.size() + d.size() - 1;
  const std::span<double> first = scratch.first(ab), second = scratch.subspan(ab, cd);
  const auto convolve = [](std::span<const double> x, std::span<const double> y, std::span<double> r) {
    std::fill(r.begin(), r.end(), 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (std::size_t j = 0; j < y.size(); ++j) r[i + j] += x[i] * y[j];
    }
  };
  convolve(a, b, first);
  convolve(c, d, second);
  for (std::size_t i = 0; i < out.size(); ++i) {
    double sum = 0.0;
    if (i < ab) sum += first[i];
    if (i < cd) sum += -second[i];
    out[i] = sum;
  }
}

}  // namespace

FrequencyMetrics frequency_metrics(const TransferFunction& tf, const FrequencyMetricsOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  FrequencyMetrics m;
  const Polynomial& den = tf.denominator();
  const std::span<const double> num_c(tf.numerator().coefficients()), den_c(den.coefficients());
  const int n = den.degree();
  const double w_scale =
      n > 0 ? std::pow(std::abs(den.coefficient(0) / den.leading_coefficient()), 1.0 / n) : 1.0;
  const double scale = (w_scale > 0.0 && std::isfinite(w_scale)) ? w_scale : 1.0;

  // Every polynomial below lives in one scratch block: |N|^2, |D|^2, their derivatives and
  // rounding bounds, the slope numerator N'D - ND', the bandwidth's drop polynomial, and
  // the root finder's memory.
  const std::size_t nn = num_c.size(), nd = den_c.size();
  const std::size_t dnn = derivative_size(nn), dnd = derivative_size(nd);
  const std::size_t slope_size = std::max(dnn + nd - 1, nn + dnd - 1);
  const std::size_t drop_size = std::max(nn, nd);
  const std::size_t widest = std::max(slope_size, drop_size);
  Scratch scratch(3 * (nn + nd) + 2 * (dnn + dnd) + slope_size + drop_size + (dnn + nd - 1) + (nn + dnd - 1) +
                  real_roots_scratch_size(widest - 1) + 3 * widest + 1);
  const std::span<double> num_scaled = scratch.take(nn), den_scaled = scratch.take(nd);
  rescale(num_c, scale, num_scaled);
  rescale(den_c, scale, den_scaled);
  const std::span<double> num_x = scratch.take(nn), den_x = scratch.take(nd);
  const std::span<double> num_bound = scratch.take(nn), den_bound = scratch.take(nd);
  magnitude_squared_into(num_scaled, false, num_x);
  magnitude_squared_into(den_scaled, false, den_x);
  magnitude_squared_into(num_scaled, true, num_bound);
  magnitude_squared_into(den_scaled, true, den_bound);
  const std::span<double> num_dx = scratch.take(dnn), den_dx = scratch.take(dnd);
  const std::span<double> num_dbound = scratch.take(dnn), den_dbound = scratch.take(dnd);
  derivative_into(num_x, num_dx);
  derivative_into(den_x, den_dx);
  derivative_into(num_bound, num_dbound);
  derivative_into(den_bound, den_dbound);
  const auto at = [](std::span<const double> c, double x) { return evaluate_lowest_first(c, x); };
  const auto gain2 = [&](double x) { return at(num_x, x) / at(den_x, x); };
  // Sign of d|G|^2/dx = (N'D - ND')/D^2, zero inside a dead zone scaled by the rounding
  // bound of the cancelled coefficients (exact maximally flat responses stay monotone).
  const auto slope_sign = [&](double x) {
    const double s = at(num_dx, x) * at(den_x, x) - at(num_x, x) * at(den_dx, x);
    const double noise = at(num_dbound, x) * at(den_bound, x) + at(num_bound, x) * at(den_dbound, x);
    return std::abs(s) <= 1e-12 * noise ? 0.0 : s;
  };

  const std::span<double> slope_numerator = scratch.take(slope_size);
  product_difference(num_dx, den_x, num_x, den_dx, slope_numerator,
                     scratch.take((dnn + nd - 1) + (nn + dnd - 1)));
  const std::span<double> root_scratch = scratch.take(real_roots_scratch_size(widest - 1));
  const std::span<double> critical_memory = scratch.take(widest);
  const std::size_t critical_count =
      trimmed_degree(slope_numerator) >= 1
          ? real_roots_in(slope_numerator, 0.0, root_magnitude_bound(slope_numerator), root_scratch, critical_memory)
          : 0;
  const std::span<const double> critical = critical_memory.first(critical_count);
  // One test point inside each interval between consecutive critical points (the slope
  // numerator keeps its sign there) and one beyond the last; its slope's sign.
  const std::span<double> signs = scratch.take(critical.size() + 1);
  if (critical.empty()) {
    signs[0] = slope_sign(1.0);
  } else {
    signs[0] = slope_sign(0.5 * critical.front());
    for (std::size_t i = 0; i + 1 < critical.size(); ++i) signs[i + 1] = slope_sign(std::sqrt(critical[i] * critical[i + 1]));
    signs[critical.size()] = slope_sign(2.0 * critical.back());
  }
  for (const double sign : signs) m.monotone_magnitude &= !(sign > 0.0);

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
  const std::span<double> drop = scratch.take(drop_size);
  const double level = options.bandwidth_level * g0;
  for (std::size_t i = 0; i < drop_size; ++i) {
    double sum = 0.0;  // N + (D level)(-1), in Polynomial's order
    if (i < nn) sum += num_x[i];
    if (i < nd) sum += -(den_x[i] * level);
    drop[i] = sum;
  }
  m.bandwidth = std::numeric_limits<double>::infinity();
  if (trimmed_degree(drop) >= 1) {
    const std::span<double> crossing_memory = scratch.take(widest);
    const std::size_t count = real_roots_in(drop, 0.0, root_magnitude_bound(drop), root_scratch, crossing_memory);
    const std::span<const double> crossings = crossing_memory.first(count);
    for (std::size_t i = 0; i < crossings.size(); ++i) {
      const double after = i + 1 < crossings.size() ? std::sqrt(crossings[i] * crossings[i + 1])
                                                    : 2.0 * crossings[i];
      if (at(drop, after) < 0.0) {
        m.bandwidth = std::sqrt(crossings[i]) * scale;
        break;
      }
    }
  }
  return m;
}

}  // namespace ctrlsweep
