#include "step_metrics.hpp"

#include <cmath>
#include <limits>

#include "signal_track.hpp"

namespace ctrlsweep {
namespace {

// Relative excess over yfinal below which a maximum is rounding noise, not overshoot.
constexpr double kOvershootNoiseFloor = 1e-9;

}  // namespace

StepMetrics step_metrics(const StepResponse& response, int output,
                         const StepMetricsOptions& options) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const SignalTrack track(response, response.output_signal(output));
  StepMetrics m;
  const double y_final = response.final_value(output);
  m.final_value = y_final;

  const Extremum highest = track.maximum();
  const Extremum lowest = track.minimum();
  const double max_error = std::max(highest.value - y_final, y_final - lowest.value);
  m.transient_time = track.last_exit(y_final, options.settling_threshold * max_error);
  const auto set_peak = [&m](const Extremum& a, const Extremum& b) {
    const Extremum& peak = std::abs(a.value) >= std::abs(b.value) ? a : b;
    m.peak = std::abs(peak.value);
    m.peak_time = peak.time;
  };

  if (y_final == 0.0 || !std::isfinite(y_final)) {
    set_peak(highest, lowest);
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
  m.undershoot_pct = std::max(0.0, -100.0 * against.value / y_final);
  set_peak(toward, against);

  const double t_low = track.first_crossing(options.rise_low * y_final, direction);
  const double t_high = track.first_crossing(options.rise_high * y_final, direction);
  m.rise_time = t_high - t_low;
  m.settling_time = track.last_exit(y_final, options.settling_threshold * std::abs(y_final));
  if (std::isfinite(t_high)) {
    // The global extremes serve when they lie after the rise.
    m.settling_min = lowest.time >= t_high ? lowest.value : track.minimum(t_high).value;
    m.settling_max = highest.time >= t_high ? highest.value : track.maximum(t_high).value;
  } else {
    m.settling_min = m.settling_max = kNaN;
  }
  return m;
}

}  // namespace ctrlsweep
