#include "engine/transient/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/transient/signal_track.hpp"
#include "engine/transient/step_response_signal.hpp"

namespace ctrlsweep {
namespace {

// Relative excess over yfinal (or below 0) under which an extremum is rounding noise,
// not overshoot (undershoot).
constexpr double kOvershootNoiseFloor = 1e-9;

}  // namespace

StepMetrics step_metrics(const StepResponse& response, int output,
                         const StepMetricsOptions& options) {
  return step_metrics(StepResponseSignal(response, response.output_signal(output)),
                      response.final_value(output), options);
}

StepMetrics step_metrics(const SampledSignal& y, double y_final, const StepMetricsOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const SignalTrack track(y);
  StepMetrics m;
  m.final_value = y_final;

  if (options.peak_only && (y_final == 0.0 || !std::isfinite(y_final))) {
    // Only max |y|: the other sense is solved only where it might be larger.
    const Extremum peak = track.largest_magnitude();
    m.peak = std::abs(peak.value);
    m.peak_time = peak.time;
    m.rise_time = m.settling_time = m.transient_time = m.settling_min = m.settling_max = kNaN;
    m.overshoot_pct = m.undershoot_pct = kNaN;
    return m;
  }
  const auto [highest, lowest] = track.extremes();
  const auto set_peak = [&m](const Extremum& a, const Extremum& b) {
    const Extremum& peak = std::abs(a.value) >= std::abs(b.value) ? a : b;
    m.peak = std::abs(peak.value);
    m.peak_time = peak.time;
  };
  const auto transient_time = [&] {
    const double max_error = std::max(highest.value - y_final, y_final - lowest.value);
    return options.peak_only ? kNaN : track.last_exit(y_final, options.settling_threshold * max_error);
  };

  if (y_final == 0.0 || !std::isfinite(y_final)) {
    set_peak(highest, lowest);
    m.transient_time = transient_time();
    m.rise_time = m.settling_time = m.settling_min = m.settling_max = kNaN;
    m.overshoot_pct = m.undershoot_pct = kNaN;
    return m;
  }
  const int direction = y_final > 0.0 ? +1 : -1;
  Extremum toward = direction > 0 ? highest : lowest;  // farthest along yfinal
  const Extremum& against = direction > 0 ? lowest : highest;
  const double excess = toward.value / y_final - 1.0;
  if (excess > kOvershootNoiseFloor) {
    m.overshoot_pct = 100.0 * excess;
  } else {
    // No overshoot: the supremum is yfinal itself, approached as t -> infinity (any
    // finite "peak time" would only be the end of the simulated horizon).
    m.overshoot_pct = 0.0;
    toward = Extremum{std::numeric_limits<double>::infinity(), y_final};
  }
  // The same floor for undershoot: a start at exactly 0 may round to -1e-16.
  m.undershoot_pct = -against.value / y_final > kOvershootNoiseFloor ? -100.0 * against.value / y_final : 0.0;
  set_peak(toward, against);
  m.transient_time = transient_time();
  if (options.peak_only) {
    m.rise_time = m.settling_time = m.settling_min = m.settling_max = kNaN;
    return m;
  }

  const double t_low = track.first_crossing(options.rise_low * y_final, direction);
  const double t_high = track.first_crossing(options.rise_high * y_final, direction);
  m.rise_time = t_high - t_low;
  m.settling_time = track.last_exit(y_final, options.settling_threshold * std::abs(y_final));
  if (std::isfinite(t_high)) {
    // The global extremes serve when they lie after the rise. The limit y_final belongs to
    // the range of y over [t_90, inf): a monotone final approach has it as its supremum (or
    // infimum), as the peak rule above takes it, not the value at the end of the horizon.
    const double low = lowest.time >= t_high ? lowest.value : track.minimum(t_high).value;
    const double high = highest.time >= t_high ? highest.value : track.maximum(t_high).value;
    m.settling_min = std::min(low, y_final);
    m.settling_max = std::max(high, y_final);
  } else {
    m.settling_min = m.settling_max = kNaN;
  }
  return m;
}

}  // namespace ctrlsweep
