#pragma once
// Independent reference for exact step metrics on any stable system given by its poles
// with their multiplicities, sharing no code with the engine: confluent partial fractions
// in long double,
//
//   y(t) = G(0) + sum_j e^{r_j t} sum_{k < m_j} c_jk t^k / k!,
//   c_jk = F_j^{(m_j - 1 - k)}(r_j) / (m_j - 1 - k)!,  F_j(s) = N(s) / (s prod_{i != j} (s - r_i)^{m_i}),
//
// the derivatives from Taylor series of the factors of F_j around r_j. Events are found on
// a grid of 0.05 / |r| of the fastest term still above 1e-14 of the response scale (ten
// times finer than the engine's), and refined by bisection in long double: extrema on the
// exact derivative, crossings on the exact value. The metrics follow docs/metrics.md.

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

namespace ctrlsweep::testing {

using LComplex = std::complex<long double>;

struct RootWithMultiplicity {
  LComplex root;
  int multiplicity = 1;
};

class ConfluentReference {
 public:
  // `roots`: distinct, conjugate-symmetric, Re < 0. `numerator`: highest power first
  // (double, as the engine gets it); the denominator is monic, prod (s - r_j)^{m_j}.
  ConfluentReference(std::vector<RootWithMultiplicity> roots, std::vector<double> numerator)
      : roots_(std::move(roots)), numerator_(numerator.begin(), numerator.end()) {
    std::vector<LComplex> den{1.0L};
    for (const auto& r : roots_) {
      for (int k = 0; k < r.multiplicity; ++k) {
        std::vector<LComplex> next(den.size() + 1, 0.0L);
        for (std::size_t i = 0; i < den.size(); ++i) next[i] += den[i], next[i + 1] -= r.root * den[i];
        den = next;
      }
    }
    for (const LComplex& c : den) denominator_.push_back(c.real());
    const long double n0 = numerator_.back(), d0 = denominator_.back();
    final_value_ = n0 / d0;
    for (const auto& r : roots_) terms_.push_back(coefficients(r));
  }

  // The denominator, highest power first, rounded to double (what the engine analyses).
  std::vector<double> denominator() const { return {denominator_.begin(), denominator_.end()}; }
  std::vector<double> numerator() const { return {numerator_.begin(), numerator_.end()}; }
  long double final_value() const { return final_value_; }

  long double value(long double t) const { return evaluate(t, false); }
  long double slope(long double t) const { return evaluate(t, true); }

  // Bound on the transient part at t: sum_j |e^{r_j t}| sum_k |c_jk| t^k / k!.
  long double tail(long double t) const {
    long double sum = 0.0L;
    for (std::size_t j = 0; j < roots_.size(); ++j) sum += term_bound(j, t);
    return sum;
  }

  struct Metrics {
    double rise_time, settling_time, transient_time, overshoot_pct, undershoot_pct, peak, peak_time, settling_min,
        settling_max;
    // For judging ill-posed comparisons: the largest and smallest extremum values.
    double highest, lowest, highest_time, lowest_time;
  };
  Metrics metrics() const;

 private:
  long double term_bound(std::size_t j, long double t) const {
    const auto& c = terms_[j];
    long double sum = 0.0L, power = 1.0L;
    for (std::size_t k = 0; k < c.size(); ++k) {
      sum += std::abs(c[k]) * power;
      power *= t / static_cast<long double>(k + 1);
    }
    return std::exp(roots_[j].root.real() * t) * sum;
  }

  // Coefficients c_jk of e^{r t} t^k / k! for root r (k = 0 .. m - 1).
  std::vector<LComplex> coefficients(const RootWithMultiplicity& r) const {
    const int m = r.multiplicity;
    // Taylor series in e = s - r to order m - 1: N(r + e), 1 / (r + e), (r - r_i + e)^{-m_i}.
    std::vector<LComplex> series = shifted_numerator(r.root, m);
    series = multiply(series, reciprocal_power(r.root, 1, m), m);
    for (const auto& other : roots_) {
      if (other.root == r.root) continue;
      series = multiply(series, reciprocal_power(r.root - other.root, other.multiplicity, m), m);
    }
    // F^{(q)}(r) / q! = series[q]; c_k = series[m - 1 - k].
    std::vector<LComplex> c(static_cast<std::size_t>(m));
    for (int k = 0; k < m; ++k) c[k] = series[m - 1 - k];
    return c;
  }
  std::vector<LComplex> shifted_numerator(LComplex r, int order) const {
    // Coefficients of N(r + e) in e, by repeated synthetic division (Taylor shift).
    std::vector<LComplex> a(numerator_.begin(), numerator_.end());  // highest first
    std::vector<LComplex> out;
    for (int q = 0; q < order; ++q) {
      if (a.empty()) {
        out.push_back(0.0L);
        continue;
      }
      std::vector<LComplex> quotient;
      LComplex acc = 0.0L;
      for (std::size_t i = 0; i < a.size(); ++i) {
        acc = acc * r + a[i];
        if (i + 1 < a.size()) quotient.push_back(acc);
      }
      out.push_back(acc);
      a = quotient;
    }
    return out;
  }
  // (a + e)^{-p} to order `order`: a^{-p} sum_q binom(-p, q) (e / a)^q.
  static std::vector<LComplex> reciprocal_power(LComplex a, int p, int order) {
    std::vector<LComplex> out(static_cast<std::size_t>(order));
    LComplex coefficient = std::pow(a, -p);
    for (int q = 0; q < order; ++q) {
      out[q] = coefficient;
      coefficient *= static_cast<long double>(-p - q) / static_cast<long double>(q + 1) / a;
    }
    return out;
  }
  static std::vector<LComplex> multiply(const std::vector<LComplex>& x, const std::vector<LComplex>& y, int order) {
    std::vector<LComplex> out(static_cast<std::size_t>(order), 0.0L);
    for (int i = 0; i < order; ++i) {
      for (int j = 0; i + j < order; ++j) out[i + j] += x[i] * y[j];
    }
    return out;
  }
  long double evaluate(long double t, bool derivative) const {
    LComplex sum = derivative ? 0.0L : final_value_;
    for (std::size_t j = 0; j < roots_.size(); ++j) {
      const LComplex r = roots_[j].root;
      const LComplex e = std::exp(r * t);
      const auto& c = terms_[j];
      LComplex polynomial = 0.0L, polynomial_slope = 0.0L;  // sum c_k t^k / k! and its derivative
      long double power = 1.0L;
      for (std::size_t k = 0; k < c.size(); ++k) {
        polynomial += c[k] * power;
        if (k + 1 < c.size()) polynomial_slope += c[k + 1] * power;
        power *= t / static_cast<long double>(k + 1);
      }
      sum += derivative ? e * (r * polynomial + polynomial_slope) : e * polynomial;
    }
    return sum.real();
  }

  std::vector<RootWithMultiplicity> roots_;
  std::vector<long double> numerator_, denominator_;
  long double final_value_ = 0.0L;
  std::vector<std::vector<LComplex>> terms_;
};

inline ConfluentReference::Metrics ConfluentReference::metrics() const {
  using ld = long double;
  const ld nan = std::numeric_limits<ld>::quiet_NaN();
  const ld yf = final_value_;
  ld scale = std::abs(yf);
  if (scale == 0.0L) scale = tail(0.0L);
  // Horizon: the transient bound below 1e-13 of the scale, and falling from there on.
  ld horizon = 1.0L;
  ld slowest = std::numeric_limits<ld>::infinity();
  for (const auto& r : roots_) slowest = std::min(slowest, -r.root.real());
  horizon = 1.0L / slowest;
  while (tail(horizon) > 1e-13L * scale || tail(1.5L * horizon) > tail(horizon)) horizon *= 1.5L;
  // Grid: 0.05 / |r| of the fastest term above 1e-14 of the scale.
  std::vector<ld> t{0.0L};
  while (t.back() < horizon) {
    ld fastest = 0.0L;
    for (std::size_t j = 0; j < roots_.size(); ++j) {
      if (term_bound(j, t.back()) > 1e-14L * scale) fastest = std::max(fastest, std::abs(roots_[j].root));
    }
    const ld step = std::min(horizon / 2000.0L, fastest > 0.0L ? 0.05L / fastest : horizon);
    t.push_back(std::min(horizon, t.back() + step));
  }
  std::vector<ld> v(t.size()), dv(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) v[k] = value(t[k]), dv[k] = slope(t[k]);

  const auto bisect = [](auto f, ld lo, ld hi) {  // f(lo) and f(hi) of opposite signs (or zero)
    const bool lo_positive = f(lo) > 0.0L;
    for (int i = 0; i < 200 && hi - lo > 1e-17L * hi; ++i) {
      const ld mid = 0.5L * (lo + hi);
      ((f(mid) > 0.0L) == lo_positive ? lo : hi) = mid;
    }
    return 0.5L * (lo + hi);
  };
  struct Ext {
    ld time, value;
  };
  std::vector<Ext> extrema{{0.0L, v[0]}, {t.back(), v.back()}};
  // The extremum inside each sample interval, if any (one per sign change of the slope).
  std::vector<int> inside(t.size(), -1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    if ((dv[k] > 0.0L) != (dv[k + 1] > 0.0L) && dv[k] != 0.0L) {
      const ld te = bisect([&](ld x) { return slope(x); }, t[k], t[k + 1]);
      inside[k] = static_cast<int>(extrema.size());
      extrema.push_back({te, value(te)});
    }
  }
  const auto highest = *std::max_element(extrema.begin(), extrema.end(), [](auto a, auto b) { return a.value < b.value; });
  const auto lowest = *std::min_element(extrema.begin(), extrema.end(), [](auto a, auto b) { return a.value < b.value; });
  Metrics m{};
  m.highest = static_cast<double>(highest.value), m.lowest = static_cast<double>(lowest.value);
  m.highest_time = static_cast<double>(highest.time), m.lowest_time = static_cast<double>(lowest.time);
  // Last exit from the band |y - c| <= band: the last interval whose maximum of |y - c|
  // (samples and extrema inside) exceeds the band, then a bisection after that maximum.
  const auto last_exit = [&](ld c, ld band) -> ld {
    const auto g = [&](ld x) { return std::abs(value(x) - c) - band; };
    if (std::abs(v.back() - c) > band) return nan;
    for (std::size_t k = t.size() - 1; k-- > 0;) {
      ld worst_time = t[k], worst = std::abs(v[k] - c);
      if (inside[k] >= 0 && std::abs(extrema[inside[k]].value - c) > worst) {
        worst = std::abs(extrema[inside[k]].value - c), worst_time = extrema[inside[k]].time;
      }
      if (worst > band) return bisect(g, worst_time, t[k + 1]);
    }
    return 0.0L;
  };
  const ld max_error = std::max(highest.value - yf, yf - lowest.value);
  m.transient_time = static_cast<double>(last_exit(yf, 0.02L * max_error));
  if (yf == 0.0L) {
    const Ext& peak = std::abs(highest.value) >= std::abs(lowest.value) ? highest : lowest;
    m.peak = static_cast<double>(std::abs(peak.value));
    m.peak_time = static_cast<double>(peak.time);
    m.rise_time = m.settling_time = m.overshoot_pct = m.undershoot_pct = m.settling_min = m.settling_max = NAN;
    return m;
  }
  const int direction = yf > 0.0L ? 1 : -1;
  Ext toward = direction > 0 ? highest : lowest;
  const Ext against = direction > 0 ? lowest : highest;
  const ld excess = toward.value / yf - 1.0L;
  if (excess > 1e-9L) {
    m.overshoot_pct = static_cast<double>(100.0L * excess);
  } else {
    m.overshoot_pct = 0.0;
    toward = {std::numeric_limits<ld>::infinity(), yf};
  }
  m.undershoot_pct = -against.value / yf > 1e-9L ? static_cast<double>(-100.0L * against.value / yf) : 0.0;
  const Ext& peak = std::abs(toward.value) >= std::abs(against.value) ? toward : against;
  m.peak = static_cast<double>(std::abs(peak.value));
  m.peak_time = static_cast<double>(peak.time);
  const auto first_crossing = [&](ld level) -> ld {
    const auto f = [&](ld x) { return (value(x) - level) * direction; };
    if (f(0.0L) >= 0.0L) return 0.0L;
    for (std::size_t k = 1; k < t.size(); ++k) {
      // A crossing between samples shows as a sample at or past the level, or as an
      // extremum past it inside the interval.
      ld hi = t[k];
      bool reached = (v[k] - level) * direction >= 0.0L;
      if (inside[k - 1] >= 0 && (extrema[inside[k - 1]].value - level) * direction >= 0.0L) {
        hi = extrema[inside[k - 1]].time, reached = true;
      }
      if (reached) return bisect(f, t[k - 1], hi);
    }
    return nan;
  };
  const ld t10 = first_crossing(0.1L * yf), t90 = first_crossing(0.9L * yf);
  m.rise_time = static_cast<double>(t90 - t10);
  m.settling_time = static_cast<double>(last_exit(yf, 0.02L * std::abs(yf)));
  if (std::isnan(t90)) {
    m.settling_min = m.settling_max = NAN;
    return m;
  }
  // Over t >= t90, the limit yf included (it is the supremum or infimum of a monotone
  // final approach).
  ld lo = std::min(value(t90), yf), hi = std::max(value(t90), yf);
  for (const Ext& e : extrema) {
    if (e.time >= t90) lo = std::min(lo, e.value), hi = std::max(hi, e.value);
  }
  m.settling_min = static_cast<double>(lo);
  m.settling_max = static_cast<double>(hi);
  return m;
}

}  // namespace ctrlsweep::testing
