#include "engine/disturbance/oscillation_estimate.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep::disturbance {

OscillationEstimate estimate_oscillation(const std::vector<TraceSample>& trace, double t_from) {
  // First differences of the uniformly sampled e: the same frequency and growth rate,
  // without the DC offset a step reference leaves in e.
  std::vector<std::pair<double, double>> signal;
  for (std::size_t k = 1; k < trace.size(); ++k) {
    if (trace[k - 1].t >= t_from) signal.emplace_back(0.5 * (trace[k - 1].t + trace[k].t), trace[k].e - trace[k - 1].e);
  }
  std::vector<double> crossings;
  std::vector<double> peak_times, peak_logs;
  double peak = 0.0, peak_time = 0.0;
  for (std::size_t k = 1; k < signal.size(); ++k) {
    const auto [ta, a] = signal[k - 1];
    const auto [tb, b] = signal[k];
    if (std::abs(b) > peak) {
      peak = std::abs(b);
      peak_time = tb;
    }
    if ((a < 0.0) != (b < 0.0) && a != b) {
      crossings.push_back(ta + (0.0 - a) / (b - a) * (tb - ta));
      if (crossings.size() >= 2 && peak > 0.0) {  // a complete half-cycle since the last crossing
        peak_times.push_back(peak_time);
        peak_logs.push_back(std::log(peak));
      }
      peak = 0.0;
    }
  }
  if (crossings.size() < 3) {
    throw InputError(fmt::format("oscillation estimate needs at least 3 zero crossings after t = {}, "
                                 "found {}", t_from, crossings.size()));
  }
  OscillationEstimate estimate;
  estimate.half_cycles = static_cast<int>(crossings.size()) - 1;
  estimate.frequency = std::numbers::pi * estimate.half_cycles / (crossings.back() - crossings.front());
  const double n = static_cast<double>(peak_times.size());
  double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0;
  for (std::size_t i = 0; i < peak_times.size(); ++i) {
    st += peak_times[i];
    sl += peak_logs[i];
    stt += peak_times[i] * peak_times[i];
    stl += peak_times[i] * peak_logs[i];
  }
  const double denominator = n * stt - st * st;
  estimate.growth_rate = denominator > 0.0 ? (n * stl - st * sl) / denominator : 0.0;
  return estimate;
}

}  // namespace ctrlsweep::disturbance
