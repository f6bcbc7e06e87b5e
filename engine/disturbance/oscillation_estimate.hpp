#pragma once
// OscillationEstimate: frequency and exponential growth rate of a sampled, roughly
// sinusoidal signal, used to compare a simulated DIDF loop with the describing-function
// prediction (the rightmost root sigma + j omega of the root locus in l).
//   frequency    pi / mean spacing of the zero crossings (linear interpolation) of the
//                first differences of e (which removes a step reference's DC offset)
//   growth_rate  least-squares slope of log |peak| over the half-cycles, 1/s
// Needs at least three zero crossings after t_from (InputError otherwise).

#include <vector>

#include "engine/disturbance/simulation.hpp"

namespace ctrlsweep::disturbance {

struct OscillationEstimate {
  double frequency = 0.0;
  double growth_rate = 0.0;
  int half_cycles = 0;
};

OscillationEstimate estimate_oscillation(const std::vector<TraceSample>& trace, double t_from);

}  // namespace ctrlsweep::disturbance
