#pragma once
// Independent reference for step metrics, deliberately sharing no code with the engine:
// the step response of G = N/D with distinct poles by partial fractions,
//   y(t) = G(0) + sum_i N(p_i) / (p_i D'(p_i)) e^{p_i t},
// sampled densely and reduced with the stepinfo definitions using linear interpolation.
// At the densities used (>= 1e6 samples) interpolation errors are far below the
// tolerances.

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

namespace ctrlsweep::testing {

using Cplx = std::complex<double>;

// Polynomials here are highest power first, as on the command line.
inline Cplx eval_highest_first(const std::vector<double>& p, Cplx s) {
  Cplx v = 0.0;
  for (double c : p) v = v * s + c;
  return v;
}

inline std::vector<double> expand_roots(const std::vector<Cplx>& roots) {
  std::vector<Cplx> c{1.0};
  for (Cplx r : roots) {
    std::vector<Cplx> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = next;
  }
  std::vector<double> out;
  for (Cplx v : c) out.push_back(v.real());
  return out;
}

struct ReferenceStep {
  std::vector<double> num, den;  // highest first; den monic
  std::vector<Cplx> poles;       // distinct
  double dc = 0.0, direct = 0.0;
  std::vector<Cplx> weights;     // coefficient of e^{p_i t}

  ReferenceStep(std::vector<double> numerator, const std::vector<Cplx>& distinct_poles)
      : num(std::move(numerator)), den(expand_roots(distinct_poles)), poles(distinct_poles) {
    const std::size_t n = den.size() - 1;
    while (num.size() < n + 1) num.insert(num.begin(), 0.0);
    direct = num.front();  // biproper part (den is monic)
    dc = eval_highest_first(num, 0.0).real() / eval_highest_first(den, 0.0).real();
    for (std::size_t i = 0; i < poles.size(); ++i) {
      Cplx derivative = 1.0;
      for (std::size_t j = 0; j < poles.size(); ++j) if (j != i) derivative *= poles[i] - poles[j];
      weights.push_back(eval_highest_first(num, poles[i]) / (poles[i] * derivative));
    }
  }
  double operator()(double t) const {
    Cplx y = dc;
    for (std::size_t i = 0; i < poles.size(); ++i) y += weights[i] * std::exp(poles[i] * t);
    return t == 0.0 ? direct : y.real();
  }
};

struct ReferenceInfo {
  double rise_time, settling_time, transient_time, overshoot_pct, undershoot_pct, peak,
      peak_time, settling_min, settling_max;
};

template <typename F>
ReferenceInfo reference_stepinfo(F y, double yf, double horizon, int samples) {
  std::vector<double> t(samples + 1), v(samples + 1);
  for (int k = 0; k <= samples; ++k) {
    t[k] = horizon * k / samples;
    v[k] = y(t[k]);
  }
  const auto crossing = [&](double level) {
    for (int k = 0; k <= samples; ++k) {
      if ((v[k] - level) * (yf > 0 ? 1 : -1) >= 0) {
        if (k == 0) return 0.0;
        return t[k - 1] + (level - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1]);
      }
    }
    return std::nan("");
  };
  const auto settle = [&](double band) {
    for (int k = samples; k >= 0; --k) {
      if (std::abs(v[k] - yf) > band) {
        if (k == samples) return std::nan("");  // not settled within the horizon
        const double level = yf + (v[k] > yf ? band : -band);
        return t[k] + (level - v[k]) / (v[k + 1] - v[k]) * (t[k + 1] - t[k]);
      }
    }
    return 0.0;
  };
  ReferenceInfo r{};
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double max_error = std::max(*hi - yf, yf - *lo);
  r.overshoot_pct = std::max(0.0, 100.0 * ((yf > 0 ? *hi : *lo) / yf - 1.0));
  r.undershoot_pct = std::max(0.0, -100.0 * (yf > 0 ? *lo : *hi) / yf);
  const auto peak_it = std::abs(*hi) >= std::abs(*lo) ? hi : lo;
  r.peak = std::abs(*peak_it);
  r.peak_time = t[peak_it - v.begin()];
  const double t10 = crossing(0.1 * yf), t90 = crossing(0.9 * yf);
  r.rise_time = t90 - t10;
  r.settling_time = settle(0.02 * std::abs(yf));
  r.transient_time = settle(0.02 * max_error);
  if (std::isnan(t90)) {
    r.settling_min = r.settling_max = std::nan("");
    return r;
  }
  const int k90 = static_cast<int>(std::ceil(t90 / horizon * samples));
  // The limit yf belongs to the range over [t90, inf) (docs/metrics.md).
  r.settling_min = std::min({0.9 * yf, yf, *std::min_element(v.begin() + k90, v.end())});
  r.settling_max = std::max({0.9 * yf, yf, *std::max_element(v.begin() + k90, v.end())});
  return r;
}

}  // namespace ctrlsweep::testing
