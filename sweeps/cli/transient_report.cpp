#include "sweeps/cli/transient_report.hpp"

#include <fmt/format.h>

#include "sweeps/cli/text_table.hpp"

namespace ctrlsweep::cli {

std::string format_roots(const std::vector<std::complex<double>>& roots) {
  std::string out;
  for (std::size_t i = 0; i < roots.size(); ++i) {
    if (i) out += ", ";
    const auto& r = roots[i];
    out += r.imag() == 0.0 ? format_number(r.real(), 5)
                           : fmt::format("{}{}{}j", format_number(r.real(), 5),
                                         r.imag() < 0 ? "-" : "+",
                                         format_number(std::abs(r.imag()), 5));
  }
  return out;
}

void add_transient_json(Json& object, const TransientAnalysis& analysis) {
  object["poles"] = json_complex_list(analysis.poles);
  add_step_metrics(object, analysis.step);
  add_frequency_metrics(object, analysis.frequency);
  add_pole_metrics(object, analysis.pole);
  object["step_path"] = to_string(analysis.path);
  object["step_samples"] = analysis.samples;
}

std::string transient_text(const TransientAnalysis& a) {
  TextTable table({"metric", "value"});
  const auto row = [&](const char* name, double value) { table.add_row({name, format_number(value, 7)}); };
  row("final_value", a.step.final_value);
  row("rise_time", a.step.rise_time);
  row("settling_time", a.step.settling_time);
  row("transient_time", a.step.transient_time);
  row("overshoot_pct", a.step.overshoot_pct);
  row("undershoot_pct", a.step.undershoot_pct);
  row("peak", a.step.peak);
  row("peak_time", a.step.peak_time);
  row("settling_min", a.step.settling_min);
  row("settling_max", a.step.settling_max);
  row("bandwidth", a.frequency.bandwidth);
  row("resonant_peak_db", a.frequency.resonant_peak_db);
  table.add_row({"monotone_magnitude", a.frequency.monotone_magnitude ? "yes" : "no"});
  row("max_real_part", a.pole.max_real_part);
  row("min_damping_ratio", a.pole.min_damping_ratio);
  return "poles: " + format_roots(a.poles) + "\n" + table.render() +
         fmt::format("step response: {} path, {} samples\n", to_string(a.path), a.samples);
}

}  // namespace ctrlsweep::cli
