#pragma once
// Step-response metrics with MATLAB's current stepinfo definitions, for
// yinit = 0 and yfinal = the model's DC gain:
//   rise_time        10% -> 90% of yfinal, interpolated (exactly solved) crossing times
//   settling_time    first T with |y - yfinal| <= 2% |yfinal| for all t >= T
//   transient_time   same with 2% of max_t |y - yfinal|
//   overshoot_pct    max(0, 100 (max y / yfinal - 1)), in the direction of yfinal
//   undershoot_pct   max(0, -100 min y / yfinal)
//   peak, peak_time  max |y| and when it occurs (exact between samples); without
//                    overshoot the peak is |yfinal|, reached as t -> inf (peak_time = inf)
//   settling_min/max min and max of y once the response has risen (t >= t_90), the
//                    limit yfinal included (the bound a monotone final approach tends to)
// When yfinal = 0 the relative metrics are NaN (undefined), as in MATLAB.

#include "engine/transient/sampled_signal.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

struct StepMetricsOptions {
  double settling_threshold = 0.02;
  double rise_low = 0.1;
  double rise_high = 0.9;
  // Only final_value, peak, peak_time, overshoot_pct and undershoot_pct (the extremes);
  // the times that need crossing searches are NaN. For a signal whose size is all that is
  // read (a control effort).
  bool peak_only = false;
};

struct StepMetrics {
  double final_value = 0.0;
  double rise_time = 0.0;
  double settling_time = 0.0;
  double transient_time = 0.0;
  double settling_min = 0.0;
  double settling_max = 0.0;
  double overshoot_pct = 0.0;
  double undershoot_pct = 0.0;
  double peak = 0.0;
  double peak_time = 0.0;
};

// Metrics of a step response `y` that settles to `y_final` (the DC gain).
StepMetrics step_metrics(const SampledSignal& y, double y_final, const StepMetricsOptions& options = {});
// The same for output `output` of an exact zero-order-hold response.
StepMetrics step_metrics(const StepResponse& response, int output = 0,
                         const StepMetricsOptions& options = {});

}  // namespace ctrlsweep
