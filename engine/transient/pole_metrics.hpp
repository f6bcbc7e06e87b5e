#pragma once
// Pole metrics: the most positive real part (stability margin) and the smallest damping
// ratio zeta = -Re(p) / |p| over all poles.

#include <complex>
#include <vector>

namespace ctrlsweep {

struct PoleMetrics {
  double max_real_part = 0.0;
  double min_damping_ratio = 1.0;
  double max_natural_frequency = 0.0;
  bool stable = false;  // every pole strictly in the open left half-plane
};

PoleMetrics pole_metrics(const std::vector<std::complex<double>>& poles);

}  // namespace ctrlsweep
