#pragma once
// OscillationEstimate: frequency and exponential growth rate of a sampled, roughly
// sinusoidal signal, used to compare a simulated DIDF loop with the describing-function
// prediction (the rightmost root sigma + j omega of the root locus in l).
//   frequency    pi / mean spacing of the zero crossings (linear interpolation) of the
//                first differences of e (which removes a step reference's DC offset)
//   growth_rate  least-squares slope of log |peak| over the half-cycles, 1/s
// Needs at least three zero crossings after t_from (InputError otherwise).
// Whether one mode is what was measured: the spread of the half-cycles' own frequencies
// pi / (c_{i+1} - c_i) (relative standard deviation) and the scatter of the log peaks
// about the fitted line (RMS, in nepers) are reported; the estimate is `reliable` with at
// least 6 half-cycles, a spread within 2 % and a scatter within 0.1 (10 % in amplitude).
// Two modes of similar size beat (the half-cycles alternate in length, the peaks wax and
// wane), and the fitted frequency then depends on where the record starts: unreliable.

#include <string>
#include <vector>

#include "engine/disturbance/simulation.hpp"

namespace ctrlsweep::disturbance {

struct OscillationEstimate {
  double frequency = 0.0;
  double growth_rate = 0.0;
  int half_cycles = 0;
  double frequency_spread = 0.0;  // relative standard deviation of the half-cycle frequencies
  double peak_scatter = 0.0;      // RMS of log |peak| about the fitted line
  bool reliable = false;
  std::string why_unreliable;     // empty when reliable
};

OscillationEstimate estimate_oscillation(const std::vector<TraceSample>& trace, double t_from);

// Marks `estimate` unreliable where its frequency is, within 2 %, where a periodic forcing
// at `forcing_frequency` (or its second harmonic) appears in samples `sample_interval`
// apart (folded about multiples of the sampling frequency): a dithered loop's periodic
// steady state, aliased, reads as a steady oscillation that is no mode of the loop.
void flag_forcing_alias(OscillationEstimate& estimate, double forcing_frequency, double sample_interval);

}  // namespace ctrlsweep::disturbance
