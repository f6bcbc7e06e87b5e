#pragma once
// Frequency-response metrics of a stable transfer function G(s), computed
// from the exact rational function |G(jw)|^2 = N(w^2) / D(w^2):
//   bandwidth            first w where |G(jw)| falls below |G(0)| - 3 dB, i.e. below
//                        |G(0)| 10^(-3/20) (MATLAB's and python-control's `bandwidth`;
//                        inf if it never does)
//   resonant_peak_db     20 log10(max_w |G(jw)| / |G(0)|) (0 when the maximum is at w = 0)
//   resonant_frequency   where that maximum occurs
//   monotone_magnitude   d|G(jw)|/dw <= 0 for all w > 0
// All three are exact: the bandwidth is the smallest positive root of N(x) - level
// |G(0)|^2 D(x), the peak is at a root of the slope numerator N'D - ND' where the slope
// changes from + to -, and monotonicity is the sign of that numerator between its
// positive roots (real_roots_in: no frequency grid, nothing between two samples can be
// missed). Frequency is normalised by (a_0/a_n)^(1/n) first. The slope's sign counts as
// zero inside a dead zone scaled by the rounding of the cancelled coefficients, so an
// exactly maximally flat response stays monotone.

#include <complex>
#include <span>
#include <vector>

#include "engine/models/transfer_function.hpp"

namespace ctrlsweep {

struct FrequencyMetrics {
  double bandwidth = 0.0;
  double resonant_peak_db = 0.0;
  double resonant_frequency = 0.0;
  bool monotone_magnitude = true;
};

// 10^(-3/10): |G|^2 / |G(0)|^2 at exactly -3 dB.
inline constexpr double kMinus3DbPowerRatio = 0.5011872336272722;

struct FrequencyMetricsOptions {
  // |G(j bandwidth)|^2 = level |G(0)|^2. The default is exactly -3 dB, 10^(-3/10) =
  // 0.501187..., as MATLAB defines the bandwidth; 0.5 would be the half-power point
  // (-3.0103 dB), up to 0.3 % higher in frequency.
  double bandwidth_level = kMinus3DbPowerRatio;
};

// Requires a stable, proper tf with nonzero DC gain for bandwidth and peak (NaN otherwise).
FrequencyMetrics frequency_metrics(const TransferFunction& tf, const FrequencyMetricsOptions& options = {});

}  // namespace ctrlsweep
