#include "engine/transient/loop_margins.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "engine/common/input_error.hpp"
#include "engine/numerics/magnitude_squared.hpp"
#include "engine/numerics/real_roots.hpp"

namespace ctrlsweep {
namespace {

using Coefficients = std::vector<double>;  // lowest power first
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

bool is_zero(std::span<const double> c) {
  return std::all_of(c.begin(), c.end(), [](double v) { return v == 0.0; });
}

// The lowest power with a nonzero coefficient; -1 for the zero polynomial.
int lowest_power(std::span<const double> c) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i] != 0.0) return static_cast<int>(i);
  }
  return -1;
}

double coefficient(std::span<const double> c, int power) { return c[static_cast<std::size_t>(power)]; }

// p(jw) by Horner's rule. The values at a located frequency come from here, not from the
// polynomials in x: |p(jw)|^2 as a polynomial in x cancels where it is small.
std::complex<double> at_jw(std::span<const double> c, double w) {
  const std::complex<double> s(0.0, w);
  std::complex<double> value = 0.0;
  for (auto it = c.rbegin(); it != c.rend(); ++it) value = value * s + *it;
  return value;
}

Coefficients product(std::span<const double> a, std::span<const double> b) {
  Coefficients r(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  }
  return r;
}

// a + sign b.
Coefficients combine(std::span<const double> a, std::span<const double> b, double sign) {
  Coefficients r(std::max(a.size(), b.size()), 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) r[i] += a[i];
  for (std::size_t i = 0; i < b.size(); ++i) r[i] += sign * b[i];
  return r;
}

Coefficients derivative(std::span<const double> c) {
  if (c.size() <= 1) return {0.0};
  Coefficients r(c.size() - 1);
  derivative_lowest_first(c, r);
  return r;
}

// p'q - pq': its positive roots are the stationary points of p/q.
Coefficients slope_numerator(std::span<const double> p, std::span<const double> q) {
  return combine(product(derivative(p), q), product(p, derivative(q)), -1.0);
}

Coefficients magnitude_squared_of(std::span<const double> p) {
  Coefficients x(p.size());
  magnitude_squared_into(p, false, x);
  return x;
}

// The roots in (0, inf), ascending; none for a constant (the zero polynomial included:
// the callers treat an identically vanishing polynomial apart).
std::vector<double> positive_roots(std::span<const double> c, const RealRootsOptions& options = {}) {
  if (trimmed_degree(c) < 1) return {};
  std::vector<double> scratch(real_roots_scratch_size(c.size() - 1)), roots(c.size() - 1);
  const std::size_t count = real_roots_in(c, 0.0, root_magnitude_bound(c), scratch, roots, options);
  roots.resize(count);
  return roots;
}

// p(jw) = E(x) + j w O(x) with x = w^2: (jw)^(2k) = (-1)^k x^k, (jw)^(2k+1) = j w (-1)^k x^k.
void split_even_odd(std::span<const double> p, Coefficients& even, Coefficients& odd) {
  even.assign((p.size() + 1) / 2, 0.0);
  odd.assign(std::max<std::size_t>(p.size() / 2, 1), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t k = i / 2;
    (i % 2 == 0 ? even : odd)[k] = k % 2 == 0 ? p[i] : -p[i];
  }
}

// The exponent of a power of two near |c_k / c_n|^(1/(n - k)), c_k the lowest nonzero
// coefficient: the geometric mean of the magnitudes of the nonzero roots (an integrator
// leaves it defined, unlike |c_0 / c_n|). None where c has no nonzero root.
std::optional<int> nonzero_root_scale_exponent(std::span<const double> c) {
  const int n = trimmed_degree(c), k = lowest_power(c);
  if (k < 0 || n - k < 1) return std::nullopt;
  const double e =
      (std::log2(std::abs(coefficient(c, k))) - std::log2(std::abs(coefficient(c, n)))) / static_cast<double>(n - k);
  if (!std::isfinite(e)) return std::nullopt;
  return static_cast<int>(std::lround(std::clamp(e, -300.0, 300.0)));
}

// lim p/q at x -> 0 and x -> inf, from the lowest and the highest terms.
double limit_at_zero(std::span<const double> p, std::span<const double> q) {
  const int kp = lowest_power(p), kq = lowest_power(q);
  if (kp < 0) return 0.0;
  if (kq < 0 || kp < kq) return kInf;
  return kp > kq ? 0.0 : coefficient(p, kp) / coefficient(q, kq);
}
double limit_at_infinity(std::span<const double> p, std::span<const double> q) {
  if (is_zero(p)) return 0.0;
  const int dp = trimmed_degree(p), dq = trimmed_degree(q);
  if (is_zero(q) || dp > dq) return kInf;
  return dp < dq ? 0.0 : coefficient(p, dp) / coefficient(q, dq);
}

struct Peak {
  double value;
  double x;  // where; +inf for the limit at infinity
};

// sup over x = w^2 >= 0 of |a(jw)|^2 / |b(jw)|^2, p = |a|^2 and q = |b|^2 as polynomials
// in x: at x = 0, at a local maximum (a root where p'q - pq', the sign of the slope, falls
// through 0), or the limit at infinity; the first of equal values (ascending x). The
// maxima stop at a Newton step of 1e-9 relative: the ratio is stationary there, so its
// value is exact to rounding all the same.
Peak ratio_peak(std::span<const double> a, std::span<const double> b, std::span<const double> p,
                std::span<const double> q) {
  Peak best{limit_at_zero(p, q), 0.0};
  RealRootsOptions maxima;
  maxima.crossing = -1;
  maxima.tolerance = 1e-9;
  for (const double x : positive_roots(slope_numerator(p, q), maxima)) {
    const double w = std::sqrt(x);
    const double px = std::norm(at_jw(a, w)), qx = std::norm(at_jw(b, w));
    const double value = qx == 0.0 ? (px == 0.0 ? 0.0 : kInf) : px / qx;
    if (value > best.value) best = {value, x};
  }
  const double tail = limit_at_infinity(p, q);
  if (tail > best.value) best = {tail, kInf};
  return best;
}

// MATLAB's wrap mod(phase, 2 pi) - pi into [-pi, pi), with its guard: a phase of -eps
// (rounding of 0) gives -pi, not a margin of +pi.
double phase_margin_from_phase(double phase) {
  if (phase < 0.0 && phase > -1e3 * kEps) phase = 0.0;
  return phase < 0.0 ? phase + kPi : phase - kPi;
}

// The delay that brings the crossover at wc onto -1 (MATLAB's utComputeDelayMargins): a
// negative margin needs a whole turn more. The tolerance is on the phase (radians), not on
// the delay, so that it does not depend on the time unit.
double delay_margin_at(double pm, double wc) {
  if (std::isinf(wc)) return 0.0;
  if (wc == 0.0) return std::abs(pm) < 1e-3 ? 0.0 : kInf;  // MATLAB: Pm = 0 at wc = 0 only
  const double lag = pm < -std::sqrt(kEps) ? pm + 2.0 * kPi : std::max(pm, 0.0);
  return lag / wc;
}

struct Crossing {
  double frequency;  // rad/s
  double margin;     // dB for a phase crossover, rad for a gain crossover
};

// The crossing with the smallest |margin| (MATLAB margin), ties to the lower frequency.
const Crossing* smallest_margin(std::vector<Crossing>& crossings) {
  std::stable_sort(crossings.begin(), crossings.end(),
                   [](const Crossing& a, const Crossing& b) { return a.frequency < b.frequency; });
  const Crossing* best = nullptr;
  for (const Crossing& c : crossings) {
    if (std::isnan(c.margin)) continue;
    if (best == nullptr || std::abs(c.margin) < std::abs(best->margin)) best = &c;
  }
  return best;
}

// A root this close to the imaginary axis, relative to its magnitude, is on it: the QR
// puts an exact axis root (K = 6 in K / (s (s+1) (s+2))) at Re p ~ +-1e-17 |p|, and that
// rounding must not decide stability.
constexpr double kAxisTolerance = 1e-12;

// How far from exact a crossing found as a polynomial root may be, checked on L(jw)
// evaluated directly: true crossings come out within ~1e-12, rounding artefacts of
// high-order loops miss by orders of magnitude.
constexpr double kCrossingTolerance = 1e-6;

// `poles`: the roots of `closed` when the caller has them (null: computed here).
bool stable_closed_loop(const Coefficients& closed, int open_loop_order,
                        const std::span<const std::complex<double>>* poles) {
  if (is_zero(closed)) return false;                           // 1 + L = 0 identically
  if (trimmed_degree(closed) < open_loop_order) return false;  // 1 + L(inf) = 0: improper loop
  if (trimmed_degree(closed) >= 1 && closed[0] == 0.0) return false;  // a pole at s = 0
  const auto stable = [](std::complex<double> root) { return root.real() < -kAxisTolerance * std::abs(root); };
  if (poles != nullptr) return std::all_of(poles->begin(), poles->end(), stable);
  const std::vector<std::complex<double>> roots = Polynomial(closed).roots();
  return std::all_of(roots.begin(), roots.end(), stable);
}

LoopMargins margins_of(const TransferFunction& open_loop, const std::span<const std::complex<double>>* closed_loop_poles);

}  // namespace

LoopMargins loop_margins(const TransferFunction& open_loop) { return margins_of(open_loop, nullptr); }

LoopMargins loop_margins(const TransferFunction& open_loop, std::span<const std::complex<double>> closed_loop_poles) {
  return margins_of(open_loop, &closed_loop_poles);
}

namespace {

LoopMargins margins_of(const TransferFunction& open_loop, const std::span<const std::complex<double>>* closed_loop_poles) {
  if (!open_loop.is_proper()) {
    throw InputError("loop margins need a proper open loop L(s) (numerator degree <= denominator degree)");
  }
  const std::span<const double> num_raw(open_loop.numerator().coefficients());
  const std::span<const double> den_raw(open_loop.denominator().coefficients());
  const int order = open_loop.denominator().degree();
  const bool biproper = !open_loop.numerator().is_zero() && open_loop.numerator().degree() == order;

  // Frequency normalisation s = 2^e s', and one power of two on N and D that brings D to
  // order one (L unchanged, |D|^2 products in range); both exact in binary.
  std::optional<int> exponent = nonzero_root_scale_exponent(combine(num_raw, den_raw, 1.0));
  if (!exponent) exponent = nonzero_root_scale_exponent(den_raw);
  if (!exponent) exponent = nonzero_root_scale_exponent(num_raw);
  const int e = exponent.value_or(0);
  const double scale = std::ldexp(1.0, e);
  Coefficients n(num_raw.size()), d(den_raw.size());
  for (std::size_t i = 0; i < n.size(); ++i) n[i] = std::ldexp(num_raw[i], static_cast<int>(i) * e);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = std::ldexp(den_raw[i], static_cast<int>(i) * e);
  double largest = 0.0;
  for (const double v : d) largest = std::max(largest, std::abs(v));
  const int shift = std::ilogb(largest);
  for (double& v : n) v = std::ldexp(v, -shift);
  for (double& v : d) v = std::ldexp(v, -shift);
  const Coefficients closed = combine(d, n, 1.0);

  LoopMargins m;
  m.closed_loop_stable = stable_closed_loop(closed, order, closed_loop_poles);

  const Coefficients n2 = magnitude_squared_of(n), d2 = magnitude_squared_of(d), c2 = magnitude_squared_of(closed);
  Coefficients en, on, ed, od;
  split_even_odd(n, en, on);
  split_even_odd(d, ed, od);
  // Im(N conj(D)) = w I(x): the phase crossovers at w > 0 are roots of I.
  const Coefficients im = combine(product(on, ed), product(en, od), -1.0);
  const Coefficients gain_gap = combine(n2, d2, -1.0);  // |N|^2 - |D|^2
  const int low_n = lowest_power(n), low_d = lowest_power(d);
  // L(0) from the lowest terms (both carry the same j^k) and L(inf) from the highest.
  const bool finite_dc = low_n >= 0 && low_n == low_d;
  const double dc = finite_dc ? coefficient(n, low_n) / coefficient(d, low_d) : kNaN;
  const double high = biproper ? coefficient(n, order) / coefficient(d, order) : 0.0;

  // Gain margin.
  std::vector<Crossing> phase_crossings;
  if (finite_dc && dc < 0.0) phase_crossings.push_back({0.0, -20.0 * std::log10(-dc)});
  const auto loop_at = [&](double x) { return at_jw(n, std::sqrt(x)) / at_jw(d, std::sqrt(x)); };
  const auto gain_margin_at = [&](double x) { return -20.0 * std::log10(std::abs(loop_at(x))); };
  if (!is_zero(im)) {
    for (const double x : positive_roots(im)) {
      const std::complex<double> l = loop_at(x);
      // A root the polynomial's rounding made (at high order its coefficients cancel by
      // many decades) is no crossing: L itself must be real there.
      if (!(std::abs(l.imag()) <= kCrossingTolerance * std::abs(l))) continue;
      if (l.real() < 0.0) phase_crossings.push_back({scale * std::sqrt(x), gain_margin_at(x)});
    }
  } else if (!is_zero(n)) {
    // L(jw) is real at every w: over each range where L < 0, |log |L|| is smallest where
    // |L| = 1 or |L| is stationary (the ends of a range are zeros or poles of L, apart from
    // w = 0 and w = inf, taken separately).
    std::vector<double> xs = positive_roots(gain_gap);
    const std::vector<double> stationary = positive_roots(slope_numerator(n2, d2));
    xs.insert(xs.end(), stationary.begin(), stationary.end());
    for (const double x : xs) {
      if (loop_at(x).real() < 0.0) phase_crossings.push_back({scale * std::sqrt(x), gain_margin_at(x)});
    }
  }
  if (biproper && high < 0.0) phase_crossings.push_back({kInf, -20.0 * std::log10(-high)});
  if (const Crossing* best = smallest_margin(phase_crossings)) {
    m.gain_margin_db = best->margin;
    m.phase_crossover_frequency = best->frequency;
  } else {
    m.gain_margin_db = kInf;
    m.phase_crossover_frequency = kNaN;
  }

  // Phase margin.
  std::vector<Crossing> gain_crossings;
  const auto phase_at = [&](double x) { return std::arg(loop_at(x)); };
  if (!is_zero(gain_gap)) {
    for (const double x : positive_roots(gain_gap)) {
      if (at_jw(d, std::sqrt(x)) == 0.0) continue;  // a pole shared with a zero: no value
      // As above: |L| itself must be 1 there (1/(s+1)^64 has |L| <= 1 everywhere, yet its
      // |N|^2 - |D|^2 rounds to a polynomial with positive roots).
      if (!(std::abs(std::abs(loop_at(x)) - 1.0) <= kCrossingTolerance)) continue;
      gain_crossings.push_back({scale * std::sqrt(x), phase_margin_from_phase(phase_at(x))});
    }
  } else if (is_zero(closed)) {
    gain_crossings.push_back({kInf, 0.0});  // L = -1: on -1 at every w
  } else {
    // |L(jw)| = 1 at every w (then L is biproper with L(0), L(inf) = +-1): the crossover
    // nearest -1 is where |1 + L| is smallest, the peak of |S|.
    const Peak peak = ratio_peak(d, closed, d2, c2);
    const double endpoint = peak.x == 0.0 ? dc : high;
    const double phase = std::isfinite(peak.x) && peak.x > 0.0 ? phase_at(peak.x) : (endpoint < 0.0 ? kPi : 0.0);
    gain_crossings.push_back({scale * std::sqrt(peak.x), phase_margin_from_phase(phase)});
  }
  m.delay_margin = kInf;
  for (const Crossing& c : gain_crossings) {
    m.delay_margin = std::min(m.delay_margin, delay_margin_at(c.margin, c.frequency));
  }
  if (m.closed_loop_stable && biproper && std::abs(high) >= 1.0) m.delay_margin = 0.0;
  if (const Crossing* best = smallest_margin(gain_crossings)) {
    m.phase_margin_deg = best->margin * (180.0 / kPi);
    m.gain_crossover_frequency = best->frequency;
  } else {
    m.phase_margin_deg = kInf;
    m.gain_crossover_frequency = kNaN;
  }

  // Peaks of S and T: infinite for an unstable closed loop.
  if (m.closed_loop_stable) {
    m.sensitivity_peak = std::sqrt(ratio_peak(d, closed, d2, c2).value);
    m.complementary_sensitivity_peak = std::sqrt(ratio_peak(n, closed, n2, c2).value);
  } else {
    m.sensitivity_peak = m.complementary_sensitivity_peak = kInf;
  }
  return m;
}

}  // namespace

}  // namespace ctrlsweep
