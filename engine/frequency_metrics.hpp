#pragma once
// Frequency-response metrics of a stable transfer function G(s) (SPEC 3.4), computed
// from the exact rational function |G(jw)|^2 = N(w^2) / D(w^2):
//   bandwidth            first w where |G(jw)| falls 3 dB below |G(0)| (inf if never)
//   resonant_peak_db     20 log10(max_w |G(jw)| / |G(0)|) (0 when the maximum is at w = 0)
//   resonant_frequency   where that maximum occurs
//   monotone_magnitude   d|G(jw)|/dw <= 0 for all w > 0
// Sign changes of the derivative numerator N'D - ND' and of N - |G(0)|^2 D / 2 are
// bracketed on a logarithmic grid spanning the pole magnitudes by three decades each
// side, then solved by bisection, after normalising frequency by (a_0/a_n)^(1/n).

#include <complex>
#include <vector>

#include "transfer_function.hpp"

namespace ctrlsweep {

struct FrequencyMetrics {
  double bandwidth = 0.0;
  double resonant_peak_db = 0.0;
  double resonant_frequency = 0.0;
  bool monotone_magnitude = true;
};

struct FrequencyMetricsOptions {
  int points_per_decade = 40;
  double decades_beyond_poles = 3.0;
};

// |p(jw)|^2 as a polynomial in x = w^2.
Polynomial magnitude_squared(const Polynomial& p);

// Requires a stable, proper tf with nonzero DC gain for bandwidth and peak (NaN otherwise).
FrequencyMetrics frequency_metrics(const TransferFunction& tf,
                                   const std::vector<std::complex<double>>& poles,
                                   const FrequencyMetricsOptions& options = {});

}  // namespace ctrlsweep
