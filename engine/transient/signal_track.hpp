#pragma once
// SignalTrack: exact location of events of a SampledSignal between its samples (level
// crossings, extrema, last exit from a band).
//
// Events are bracketed from the samples, started from the cubic Hermite interpolant of
// the sampled values and derivatives (both exact), and solved by safeguarded Newton on
// the exact evaluation SampledSignal::at, so their accuracy does not depend on the
// sampling density. The grid may be non-uniform. A SignalTrack borrows the signal: it
// must not outlive it.

#include <array>
#include <cstddef>
#include <span>

#include "engine/transient/sampled_signal.hpp"

namespace ctrlsweep {

struct Extremum {
  double time = 0.0;
  double value = 0.0;
};

class SignalTrack {
 public:
  explicit SignalTrack(const SampledSignal& signal);

  // First time t >= 0 at which the signal reaches `level` moving in `direction`
  // (+1 upward, -1 downward); 0 if it starts there; NaN if it never does.
  double first_crossing(double level, int direction) const;

  // Global maximum and minimum over [t_from, horizon], including the value at t_from. A
  // sample slope within its own rounding (SampledSignal::slope_is_rounding) has no sign:
  // the flat start of an all-pole response (y ~ t^n, a computed slope of -3e-16 at t = 0)
  // is no extremum between samples, and Newton on a slope made of rounding would only
  // bisect down to the time tolerance.
  Extremum maximum(double t_from = 0.0) const;
  Extremum minimum(double t_from = 0.0) const;
  // Both over the whole signal in one pass over the samples; the same results as
  // maximum() and minimum().
  struct Extremes {
    Extremum highest, lowest;
  };
  Extremes extremes() const;
  // The larger in magnitude of extremes()' two (the highest on a tie), the same extremum,
  // with the other sense solved only where its samples or estimates might exceed it.
  Extremum largest_magnitude() const;

  // Smallest T such that |signal(t) - center| <= band for all t in [T, horizon]; NaN when
  // the signal is outside the band at the horizon.
  double last_exit(double center, double band) const;

 private:
  double step(int k) const { return times_[k + 1] - times_[k]; }
  double crossing_in_interval(int k, double level, double lo, double hi) const;
  // Exact extremum inside sample interval k (where the slope changes sign).
  Extremum extremum_in_interval(int k) const;
  // Largest (sense = +1) or smallest (sense = -1) value of the Hermite interpolant in
  // interval k, used to rank candidate extrema before the exact solve.
  double hermite_extreme_estimate(int k, int sense) const;
  // The extreme of each sense (+1 largest, -1 smallest) over [t_from, horizon], the
  // senses in one pass over the samples.
  template <std::size_t N>
  std::array<Extremum, N> extremes_from(double t_from, const std::array<int, N>& senses) const;
  // extremes_from in two steps: the pass over the samples (the best sample of each sense
  // and the two best Hermite estimates of its interior turning points), then the exact
  // solve of one sense's candidates.
  template <std::size_t N>
  struct ExtremeScan {
    double t_from = 0.0;
    std::array<int, N> senses{};
    std::array<Extremum, N> best{};
    std::array<double, N> top{}, runner_up{};  // sense * estimate
    std::array<int, N> top_interval{};
    int first_interval = 0;
    double scale = 0.0;
    // What an estimate may be off by, for sense i.
    double margin(std::size_t i) const;
  };
  template <std::size_t N>
  ExtremeScan<N> scan_extremes(double t_from, const std::array<int, N>& senses) const;
  template <std::size_t N>
  Extremum resolve_extreme(const ExtremeScan<N>& scan, std::size_t i) const;
  // sense * the Hermite estimate of a turning point of that sense in interval k; -inf
  // where there is none.
  double candidate_estimate(int k, int sense) const;

  const SampledSignal& signal_;
  std::span<const double> times_, values_, slopes_;
};

}  // namespace ctrlsweep
