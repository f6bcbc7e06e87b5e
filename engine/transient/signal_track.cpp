#include "engine/transient/signal_track.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctrlsweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Cubic Hermite on theta in [0, 1] with end values v0, v1 and end slopes (per unit
// theta) m0, m1: p(theta) = ((a theta + b) theta + m0) theta + v0.
struct HermiteCubic {
  double a, b, c, d;
  HermiteCubic(double v0, double v1, double m0, double m1)
      : a(2.0 * v0 - 2.0 * v1 + m0 + m1), b(-3.0 * v0 + 3.0 * v1 - 2.0 * m0 - m1), c(m0), d(v0) {}
  double operator()(double theta) const { return ((a * theta + b) * theta + c) * theta + d; }
  double slope(double theta) const { return (3.0 * a * theta + 2.0 * b) * theta + c; }
  // Root of p(theta) - level in [lo, hi], given a sign change there, by Newton on the
  // cubic safeguarded by bisection. Only a starting guess for Newton on the exact signal:
  // 1e-7 of the interval is far inside the interpolant's own error, and Newton converges
  // quadratically from there.
  double root(double level, double lo, double hi) const {
    const double f_lo = (*this)(lo) - level;
    double theta = 0.5 * (lo + hi);
    for (int i = 0; i < 40; ++i) {
      const double f = (*this)(theta) - level;
      if (f == 0.0) return theta;
      if ((f < 0.0) == (f_lo < 0.0)) {
        lo = theta;
      } else {
        hi = theta;
      }
      const double df = slope(theta);
      double next = df != 0.0 ? theta - f / df : kNaN;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - theta) <= 1e-7 || hi - lo <= 1e-7) return next;
      theta = next;
    }
    return theta;
  }
};

// Safeguarded Newton for g(t) = 0 on [lo, hi] with a sign change, g and g' exact.
template <typename Evaluate>
double solve_bracketed(Evaluate evaluate, double lo, double hi, double g_lo, double guess,
                       double time_tolerance, double newton_accept) {
  double t = std::clamp(guess, lo, hi);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const auto [g, dg] = evaluate(t);
    if (g == 0.0) return t;
    if ((g < 0.0) == (g_lo < 0.0)) {
      lo = t;
      g_lo = g;
    } else {
      hi = t;
    }
    double next = (dg != 0.0 && std::isfinite(dg)) ? t - g / dg : kNaN;
    const bool newton = next > lo && next < hi;
    if (!newton) next = 0.5 * (lo + hi);
    // Newton converges quadratically from the Hermite guess: once a step is below
    // `newton_accept`, the error left after it is below its square, far under tolerance.
    if (newton && std::abs(next - t) <= newton_accept) return next;
    if (std::abs(next - t) <= time_tolerance || hi - lo <= time_tolerance) return next;
    t = next;
  }
  return t;
}

}  // namespace

SignalTrack::SignalTrack(const SampledSignal& signal)
    : signal_(signal), times_(signal.times()), values_(signal.values()), slopes_(signal.slopes()) {}

double SignalTrack::crossing_in_interval(int k, double level, double lo, double hi) const {
  const double h = step(k);
  const HermiteCubic cubic(values_[k], values_[k + 1], h * slopes_[k], h * slopes_[k + 1]);
  const double t_k = times_[k];
  const double theta_lo = (lo - t_k) / h, theta_hi = (hi - t_k) / h;
  const double g_lo = (lo == t_k ? values_[k] : signal_.at(lo).value) - level;
  // A Hermite estimate outside the exact bracket (sign disagreement) is clamped there.
  const double guess = t_k + h * cubic.root(level, theta_lo, theta_hi);
  auto evaluate = [&](double t) {
    const SignalJet j = signal_.at(t);
    return std::pair{j.value - level, j.slope};
  };
  return solve_bracketed(evaluate, lo, hi, g_lo, guess, 1e-13 * h + 1e-300, 1e-6 * h);
}

double SignalTrack::first_crossing(double level, int direction) const {
  const auto reached = [&](double v) { return direction * (v - level) >= 0.0; };
  if (reached(values_[0])) return 0.0;
  const int n = static_cast<int>(values_.size());
  for (int k = 1; k < n; ++k) {
    if (reached(values_[k])) return crossing_in_interval(k - 1, level, times_[k - 1], times_[k]);
    // A brief excursion past the level between two samples that both fall short: an
    // extremum in the direction of travel inside the interval, solved exactly.
    if (direction * slopes_[k - 1] > 0.0 && direction * slopes_[k] < 0.0) {
      const double estimate = hermite_extreme_estimate(k - 1, direction);
      const double gap =
          std::abs(level - std::max(direction * values_[k - 1], direction * values_[k]) * direction);
      if (direction * (estimate - level) < -0.2 * gap) continue;
      const Extremum peak = extremum_in_interval(k - 1);
      if (reached(peak.value)) return crossing_in_interval(k - 1, level, times_[k - 1], peak.time);
    }
  }
  return kNaN;
}

Extremum SignalTrack::extremum_in_interval(int k) const {
  const double h = step(k);
  const double t_k = times_[k];
  const double c0 = signal_.at(t_k).curvature;
  const double c1 = signal_.at(times_[k + 1]).curvature;
  const HermiteCubic slope_cubic(slopes_[k], slopes_[k + 1], h * c0, h * c1);
  const double guess = t_k + h * slope_cubic.root(0.0, 0.0, 1.0);
  auto evaluate = [&](double t) {
    const SignalJet j = signal_.at(t);
    return std::pair{j.slope, j.curvature};
  };
  const double t =
      solve_bracketed(evaluate, t_k, t_k + h, slopes_[k], guess, 1e-13 * h + 1e-300, 1e-6 * h);
  return Extremum{t, signal_.at(t).value};
}

double SignalTrack::hermite_extreme_estimate(int k, int sense) const {
  const double h = step(k);
  const HermiteCubic cubic(values_[k], values_[k + 1], h * slopes_[k], h * slopes_[k + 1]);
  double best = sense * std::max(sense * values_[k], sense * values_[k + 1]);
  // Stationary points of the cubic: roots of 3a x^2 + 2b x + c.
  const double qa = 3.0 * cubic.a, qb = 2.0 * cubic.b, qc = cubic.c;
  double roots[2];
  int count = 0;
  if (std::abs(qa) < 1e-300) {
    if (qb != 0.0) roots[count++] = -qc / qb;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      roots[count++] = (-qb + sq) / (2.0 * qa);
      roots[count++] = (-qb - sq) / (2.0 * qa);
    }
  }
  for (int i = 0; i < count; ++i) {
    if (roots[i] > 0.0 && roots[i] < 1.0) best = sense * std::max(sense * best, sense * cubic(roots[i]));
  }
  return best;
}

template <std::size_t N>
SignalTrack::ExtremeScan<N> SignalTrack::scan_extremes(double t_from, const std::array<int, N>& senses) const {
  const int last = static_cast<int>(values_.size()) - 1;
  ExtremeScan<N> scan;
  scan.t_from = t_from;
  scan.senses = senses;
  scan.best.fill(Extremum{t_from, t_from == 0.0 ? values_[0] : signal_.at(t_from).value});
  // First sample at or after t_from (up to rounding of the grid times).
  const double t_key = t_from - 1e-12 * std::max(std::abs(t_from), times_[std::min(1, last)]);
  const int first_full = std::min(
      last, static_cast<int>(std::lower_bound(times_.begin(), times_.end(), t_key) - times_.begin()));
  // Sample candidates.
  for (int k = first_full; k <= last; ++k) {
    for (std::size_t i = 0; i < N; ++i) {
      if (senses[i] * values_[k] > senses[i] * scan.best[i].value) scan.best[i] = Extremum{times_[k], values_[k]};
    }
  }
  // Interior candidates: slope changes from +sense to -sense inside an interval, ranked by
  // their cubic Hermite estimates. The estimate's error is up to ~2e-4 of the signal's
  // scale (resolution 0.5: (h |p|)^4 / 384): every candidate within that of the best
  // estimate is solved exactly, not only the best (which missed the true extremum where
  // two turning points of the same sense were that close).
  scan.scale = std::max(std::abs(values_[last]), std::abs(values_[0]));
  // The two best estimates and where the best is; a second pass only where the runner-up
  // is within the margin too (rare: two turning points of one sense nearly level).
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  scan.top.fill(kNone);
  scan.runner_up.fill(kNone);
  scan.top_interval.fill(-1);
  scan.first_interval = std::max(0, first_full - 1);
  for (int k = scan.first_interval; k < last; ++k) {
    for (std::size_t i = 0; i < N; ++i) {
      const double estimate = candidate_estimate(k, senses[i]);
      if (estimate > scan.top[i]) {
        scan.runner_up[i] = scan.top[i];
        scan.top[i] = estimate;
        scan.top_interval[i] = k;
      } else if (estimate > scan.runner_up[i]) {
        scan.runner_up[i] = estimate;
      }
    }
  }
  return scan;
}

double SignalTrack::candidate_estimate(int k, int sense) const {
  // A sign change, unless one of the two slopes is rounding (asked only then).
  if (sense * slopes_[k] > 0.0 && sense * slopes_[k + 1] < 0.0 && !signal_.slope_is_rounding(k) &&
      !signal_.slope_is_rounding(k + 1)) {
    return sense * hermite_extreme_estimate(k, sense);
  }
  return -std::numeric_limits<double>::infinity();
}

template <std::size_t N>
double SignalTrack::ExtremeScan<N>::margin(std::size_t i) const {
  return 2e-4 * std::max(scale, std::abs(best[i].value));
}

template <std::size_t N>
Extremum SignalTrack::resolve_extreme(const ExtremeScan<N>& scan, std::size_t i) const {
  const int last = static_cast<int>(values_.size()) - 1;
  const int sense = scan.senses[i];
  Extremum best = scan.best[i];
  const double threshold = std::max(scan.top[i], sense * best.value) - scan.margin(i);
  const auto consider = [&](int k) {
    const Extremum candidate = extremum_in_interval(k);
    if (candidate.time >= scan.t_from && sense * candidate.value > sense * best.value) best = candidate;
  };
  if (!(scan.top[i] >= threshold)) return best;
  if (!(scan.runner_up[i] >= threshold)) {
    consider(scan.top_interval[i]);
    return best;
  }
  for (int k = scan.first_interval; k < last; ++k) {
    if (candidate_estimate(k, sense) >= threshold) consider(k);
  }
  return best;
}

template <std::size_t N>
std::array<Extremum, N> SignalTrack::extremes_from(double t_from, const std::array<int, N>& senses) const {
  const ExtremeScan<N> scan = scan_extremes<N>(t_from, senses);
  std::array<Extremum, N> best;
  for (std::size_t i = 0; i < N; ++i) best[i] = resolve_extreme(scan, i);
  return best;
}

Extremum SignalTrack::largest_magnitude() const {
  const ExtremeScan<2> scan = scan_extremes<2>(0.0, {+1, -1});
  // How far each sense can reach: its best sample or its best estimate, plus the
  // estimates' error margin taken at the size of the whole signal (the larger sense's, not
  // the weaker one's own, where the signal returns to 0); the one that reaches farther is
  // solved first.
  const double size = std::max({scan.scale, std::abs(scan.best[0].value), std::abs(scan.best[1].value)});
  const auto reach = [&](std::size_t i) {
    return std::max(scan.senses[i] * scan.best[i].value, scan.top[i]) + 2e-4 * size;
  };
  const std::size_t first = reach(0) >= reach(1) ? 0 : 1, second = 1 - first;
  const Extremum a = resolve_extreme(scan, first);
  // The other only where it might exceed it (the two as extremes() and its peak rule:
  // the larger magnitude, the highest on a tie).
  if (reach(second) < std::abs(a.value)) return a;
  const Extremum b = resolve_extreme(scan, second);
  const Extremum& highest = first == 0 ? a : b;
  const Extremum& lowest = first == 0 ? b : a;
  return std::abs(highest.value) >= std::abs(lowest.value) ? highest : lowest;
}

Extremum SignalTrack::maximum(double t_from) const { return extremes_from<1>(t_from, {+1})[0]; }
Extremum SignalTrack::minimum(double t_from) const { return extremes_from<1>(t_from, {-1})[0]; }

SignalTrack::Extremes SignalTrack::extremes() const {
  const std::array<Extremum, 2> both = extremes_from<2>(0.0, {+1, -1});
  return {both[0], both[1]};
}

double SignalTrack::last_exit(double center, double band) const {
  const int last = static_cast<int>(values_.size()) - 1;
  const auto outside = [&](double v) { return std::abs(v - center) > band; };
  int last_out = -1;
  for (int k = last; k >= 0; --k) {
    if (outside(values_[k])) {
      last_out = k;
      break;
    }
  }
  if (last_out == last) return kNaN;
  // An excursion between two in-band samples, later than the last out-of-band sample.
  for (int k = last - 1; k > last_out; --k) {
    if (slopes_[k] * slopes_[k + 1] >= 0.0) continue;
    const int sense = slopes_[k] > 0.0 ? +1 : -1;
    const double estimate = hermite_extreme_estimate(k, sense);
    if (std::abs(estimate - center) < 0.8 * band) continue;
    const Extremum peak = extremum_in_interval(k);
    if (!outside(peak.value)) continue;
    const double level = center + (peak.value > center ? band : -band);
    return crossing_in_interval(k, level, peak.time, times_[k + 1]);
  }
  if (last_out < 0) return 0.0;
  const double level = center + (values_[last_out] > center ? band : -band);
  return crossing_in_interval(last_out, level, times_[last_out], times_[last_out + 1]);
}

}  // namespace ctrlsweep
