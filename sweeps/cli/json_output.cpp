#include "sweeps/cli/json_output.hpp"

#include <cmath>

namespace ctrlsweep::cli {

Json json_number(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

Json json_complex_list(const std::vector<std::complex<double>>& values) {
  Json list = Json::array();
  for (const auto& v : values) list.push_back(Json::array({json_number(v.real()), json_number(v.imag())}));
  return list;
}

Json json_number_list(const std::vector<double>& values) {
  Json list = Json::array();
  for (double v : values) list.push_back(json_number(v));
  return list;
}

Json json_polynomial(const Polynomial& p) { return json_number_list(p.highest_first()); }

void add_step_metrics(Json& o, const StepMetrics& m) {
  o["final_value"] = json_number(m.final_value);
  o["rise_time"] = json_number(m.rise_time);
  o["settling_time"] = json_number(m.settling_time);
  o["transient_time"] = json_number(m.transient_time);
  o["settling_min"] = json_number(m.settling_min);
  o["settling_max"] = json_number(m.settling_max);
  o["overshoot_pct"] = json_number(m.overshoot_pct);
  o["undershoot_pct"] = json_number(m.undershoot_pct);
  o["peak"] = json_number(m.peak);
  o["peak_time"] = json_number(m.peak_time);
}

void add_frequency_metrics(Json& o, const FrequencyMetrics& m) {
  o["bandwidth"] = json_number(m.bandwidth);
  o["resonant_peak_db"] = json_number(m.resonant_peak_db);
  o["resonant_frequency"] = json_number(m.resonant_frequency);
  o["monotone_magnitude"] = m.monotone_magnitude;
}

void add_pole_metrics(Json& o, const PoleMetrics& m) {
  o["stable"] = m.stable;
  o["max_real_part"] = json_number(m.max_real_part);
  o["min_damping_ratio"] = json_number(m.min_damping_ratio);
  o["max_natural_frequency"] = json_number(m.max_natural_frequency);
}

}  // namespace ctrlsweep::cli
