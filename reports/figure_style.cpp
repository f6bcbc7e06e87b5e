#include "reports/figure_style.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "engine/scenario.hpp"

namespace ctrlsweep::reports {
namespace {

// The number starting at text[i] (a digit, or a sign/point followed by one) and its end.
bool number_at(std::string_view text, std::size_t i, double& value, std::size_t& end) {
  const auto digit = [&](std::size_t j) { return j < text.size() && std::isdigit(static_cast<unsigned char>(text[j])); };
  if (!(digit(i) || ((text[i] == '-' || text[i] == '.') && digit(i + 1)))) return false;
  const std::string rest(text.substr(i, 64));
  char* stop = nullptr;
  value = std::strtod(rest.c_str(), &stop);
  end = i + static_cast<std::size_t>(stop - rest.c_str());
  return end > i;
}

}  // namespace

std::string series_colour(std::size_t index) { return kSeriesColours[index % kSeriesColourCount]; }
int series_dash(std::size_t index) { return static_cast<int>(index / kSeriesColourCount % 5) + 1; }

bool natural_less(std::string_view a, std::string_view b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    double x = 0.0, y = 0.0;
    std::size_t ei = 0, ej = 0;
    if (number_at(a, i, x, ei) && number_at(b, j, y, ej)) {
      if (x != y) return x < y;
      i = ei;
      j = ej;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::string axis_label(std::string_view scenario, std::string_view key) {
  for (const auto& s : scenario_registry()) {
    if (s->name() != scenario) continue;
    for (const ParameterSpec& p : s->schema().specs()) {
      if (p.name == key && !p.unit.empty()) return std::string(key) + " (" + p.unit + ")";
    }
  }
  return std::string(key);
}

std::string signal_label(std::string_view family, std::string_view signal) {
  std::string unit;
  if (family == "pendubot") unit = signal == "u" ? "N m" : (signal == "theta1" || signal == "theta2") ? "rad" : "";
  if (family == "disturbance" && signal == "w_hat") unit = "rad/s";
  return unit.empty() ? std::string(signal) : std::string(signal) + " (" + unit + ")";
}

std::string legend_title(std::string_view title) {
  if (title.size() <= kMaxLegendTitle) return std::string(title);
  return std::string(title.substr(0, kMaxLegendTitle - 3)) + "...";
}

bool log_spaced(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() < 3 || values.front() <= 0.0 || values.back() / values.front() < 10.0) return false;
  const double step = std::log(values[1] / values[0]);
  for (std::size_t i = 2; i < values.size(); ++i) {
    if (std::abs(std::log(values[i] / values[i - 1]) - step) > 1e-6 * std::abs(step)) return false;
  }
  return true;
}

TraceRange trace_range(const std::vector<double>& all) {
  std::vector<double> v;
  for (const double x : all) {
    if (std::isfinite(x)) v.push_back(x);
  }
  TraceRange r;
  if (v.empty()) return r;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
  double low = at(0.01), high = at(0.99);
  // Widen to the whole data when the band already holds nearly all of its extent.
  if (v.front() >= low - 0.5 * (high - low)) low = v.front();
  if (v.back() <= high + 0.5 * (high - low)) high = v.back();
  r.clipped = v.front() < low || v.back() > high;
  // A constant signal still gets a visible band around its value.
  const double pad = high > low ? 0.1 * (high - low) : 0.05 * std::max(1.0, std::abs(high));
  r.low = low - pad;
  r.high = high + pad;
  return r;
}

double settled_time(const std::vector<std::vector<std::vector<double>>>& curves) {
  double settled = 0.0, end = 0.0;
  for (const auto& rows : curves) {
    if (rows.empty()) continue;
    end = std::max(end, rows.back()[0]);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& r : rows) {
      if (std::isfinite(r[1])) lo = std::min(lo, r[1]), hi = std::max(hi, r[1]);
    }
    if (!std::isfinite(lo)) continue;
    const double final_value = rows.back()[1], band = 0.02 * std::max(hi - lo, 1e-300);
    double last_out = 0.0;
    for (const auto& r : rows) {
      if (std::isfinite(r[1]) && std::abs(r[1] - final_value) > band) last_out = r[0];
    }
    settled = std::max(settled, last_out);
  }
  return settled > 0.0 ? settled : end;
}

}  // namespace ctrlsweep::reports
