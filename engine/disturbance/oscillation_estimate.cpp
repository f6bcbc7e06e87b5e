#include "engine/disturbance/oscillation_estimate.hpp"

#include <algorithm>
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
  // How well one mode describes the record.
  double sum = 0.0, sum_squares = 0.0;
  for (std::size_t i = 1; i < crossings.size(); ++i) {
    const double w = std::numbers::pi / (crossings[i] - crossings[i - 1]);
    sum += w;
    sum_squares += w * w;
  }
  const double count = static_cast<double>(crossings.size() - 1);
  const double mean = sum / count;
  estimate.frequency_spread = std::sqrt(std::max(0.0, sum_squares / count - mean * mean)) / mean;
  const double intercept = n > 0.0 ? (sl - estimate.growth_rate * st) / n : 0.0;
  double scatter = 0.0;
  for (std::size_t i = 0; i < peak_times.size(); ++i) {
    const double r = peak_logs[i] - (intercept + estimate.growth_rate * peak_times[i]);
    scatter += r * r;
  }
  estimate.peak_scatter = n > 0.0 ? std::sqrt(scatter / n) : 0.0;
  if (estimate.half_cycles < 6) {
    estimate.why_unreliable = fmt::format("{} half-cycles (at least 6 wanted)", estimate.half_cycles);
  } else if (estimate.frequency_spread > 0.02) {
    estimate.why_unreliable =
        fmt::format("the half-cycles' frequencies spread by {:.1f} % (more than one mode)", 100.0 * estimate.frequency_spread);
  } else if (estimate.peak_scatter > 0.1) {
    estimate.why_unreliable = fmt::format("the peaks scatter by {:.2f} about one exponential (more than one mode)",
                                          estimate.peak_scatter);
  }
  estimate.reliable = estimate.why_unreliable.empty();
  return estimate;
}

void flag_forcing_alias(OscillationEstimate& estimate, double forcing_frequency, double sample_interval) {
  const double sampling = 2.0 * std::numbers::pi / sample_interval;
  for (const int harmonic : {1, 2}) {
    const double w = harmonic * forcing_frequency;
    const double alias = std::abs(w - sampling * std::round(w / sampling));
    if (alias > 0.0 && std::abs(estimate.frequency - alias) <= 0.02 * alias) {
      estimate.reliable = false;
      estimate.why_unreliable = fmt::format(
          "its frequency is where the forcing at {:.6g} rad/s (harmonic {}) appears in samples {:.3g} s apart, {:.6g} "
          "rad/s: a periodic steady state, not a mode",
          forcing_frequency, harmonic, sample_interval, alias);
      return;
    }
  }
}

}  // namespace ctrlsweep::disturbance
