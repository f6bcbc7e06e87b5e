#include "engine/disturbance/disturbance_profile.hpp"

#include <cmath>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep::disturbance {

FrequencyProfile parse_frequency_profile(std::string_view name) {
  if (name == "constant") return FrequencyProfile::kConstant;
  if (name == "step") return FrequencyProfile::kStep;
  if (name == "drift") return FrequencyProfile::kDrift;
  if (name == "fm") return FrequencyProfile::kFm;
  throw InputError(fmt::format("unknown profile '{}' (expected constant, step, drift or fm)", name));
}

std::string_view to_string(FrequencyProfile profile) {
  switch (profile) {
    case FrequencyProfile::kConstant: return "constant";
    case FrequencyProfile::kStep: return "step";
    case FrequencyProfile::kDrift: return "drift";
    case FrequencyProfile::kFm: return "fm";
  }
  return "constant";
}

double DisturbanceSignal::frequency(double t) const {
  switch (profile) {
    case FrequencyProfile::kConstant: return w_d;
    case FrequencyProfile::kStep: return t < t_s ? w_d : w_d2;
    case FrequencyProfile::kDrift: return w_d + drift_rate * t;
    case FrequencyProfile::kFm: return w_d + dw * std::sin(w_m * t);
  }
  return w_d;
}

double DisturbanceSignal::phase(double t) const {
  switch (profile) {
    case FrequencyProfile::kConstant: return phase0 + w_d * t;
    case FrequencyProfile::kStep:
      return t < t_s ? phase0 + w_d * t : phase0 + w_d * t_s + w_d2 * (t - t_s);
    case FrequencyProfile::kDrift: return phase0 + w_d * t + 0.5 * drift_rate * t * t;
    case FrequencyProfile::kFm: return phase0 + w_d * t + dw * (1.0 - std::cos(w_m * t)) / w_m;
  }
  return phase0 + w_d * t;
}

double DisturbanceSignal::value(double t) const { return amplitude * std::cos(phase(t)); }

double DisturbanceSignal::mean_frequency(double t0, double t1) const {
  return t1 > t0 ? (phase(t1) - phase(t0)) / (t1 - t0) : frequency(t0);
}

}  // namespace ctrlsweep::disturbance
