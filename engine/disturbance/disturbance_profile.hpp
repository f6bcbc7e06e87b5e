#pragma once
// The periodic disturbance d(t) = A_d cos(phi(t)), phi' = w_d(t), phi(0) = phi_d.
// The phase is integrated analytically for every profile, so it adds no ODE
// state and no integration error:
//   constant  w_d(t) = w_d
//   step      w_d(t) = w_d before t_s, w_d2 after
//   drift     w_d(t) = w_d + drift_rate t
//   fm        w_d(t) = w_d + dw sin(w_m t)

#include <string_view>

namespace ctrlsweep::disturbance {

enum class FrequencyProfile { kConstant, kStep, kDrift, kFm };

FrequencyProfile parse_frequency_profile(std::string_view name);  // InputError otherwise
std::string_view to_string(FrequencyProfile profile);

struct DisturbanceSignal {
  double amplitude = 1.0;  // A_d
  double phase0 = 0.0;     // phi_d (rad)
  FrequencyProfile profile = FrequencyProfile::kConstant;
  double w_d = 100.0;      // rad/s
  double w_d2 = 100.0;     // step: frequency after t_s
  double t_s = 0.5;        // step time (s)
  double drift_rate = 0.0; // rad/s^2
  double dw = 0.0;         // fm deviation (rad/s)
  double w_m = 1.0;        // fm modulation frequency (rad/s)

  double frequency(double t) const;
  double phase(double t) const;
  double value(double t) const;
  // Mean frequency over [t0, t1]: (phi(t1) - phi(t0)) / (t1 - t0).
  double mean_frequency(double t0, double t1) const;
};

}  // namespace ctrlsweep::disturbance
