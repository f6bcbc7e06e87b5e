#include "reports/figure_style.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "engine/catalog/scenario_catalog.hpp"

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

std::string series_dash(std::size_t index) {
  static constexpr const char* kDashes[kDashCount] = {"1",     "2",     "3",
                                                      "4",     "5",     "(16,6)",
                                                      "(2,6)", "(12,4,2,4,2,4)", "(8,4,8,4,2,4)"};
  return kDashes[index % kDashCount];
}

int style_index(std::size_t colour, std::size_t dash) {
  // Colour and dash cycle together; 8 and 9 are coprime, so the index with colour c and
  // dash d is unique below 72 (the Chinese remainder theorem): search it.
  for (std::size_t i = 0; i < kSeriesColourCount * kDashCount; ++i) {
    if (i % kSeriesColourCount == colour % kSeriesColourCount && i % kDashCount == dash % kDashCount) {
      return static_cast<int>(i);
    }
  }
  return 0;  // unreachable: the two counts are coprime
}

std::string ramp_colour(double t) {
  // Viridis control points at 0, 0.25, 0.5, 0.75 (its yellow at 1 left out).
  static constexpr double kStops[4][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}};
  const double x = std::clamp(t, 0.0, 1.0) * 3.0;
  const auto i = static_cast<std::size_t>(std::min(x, 2.999));
  const double u = x - static_cast<double>(i);
  int rgb[3];
  for (int c = 0; c < 3; ++c) rgb[c] = static_cast<int>(std::lround(kStops[i][c] + u * (kStops[i + 1][c] - kStops[i][c])));
  return fmt::format("#{:02X}{:02X}{:02X}", rgb[0], rgb[1], rgb[2]);
}

int series_point_type(std::size_t index) {
  // gnuplot: 7 filled circle, 4 open square, 9 filled triangle, 12 open diamond,
  // 5 filled square, 8 open triangle, 13 filled diamond, 6 open circle.
  static constexpr int kTypes[] = {7, 4, 9, 12, 5, 8, 13, 6};
  return kTypes[index % std::size(kTypes)];
}

double point_size(int point_type) {
  const bool open = point_type == 4 || point_type == 6 || point_type == 8 || point_type == 12;
  return open ? 1.0 : 0.6;
}

namespace {

// `figure` without its series, legend and panels: the frame a panel of it starts from.
GnuplotFigure frame_of(const GnuplotFigure& figure) {
  GnuplotFigure frame = figure;
  frame.series.clear();
  frame.legend.clear();
  frame.panels.clear();
  frame.name.clear();
  frame.caption.clear();
  frame.extra.clear();  // the figure's own extra commands apply to every panel (render)
  return frame;
}

}  // namespace

bool apply_factored_style(GnuplotFigure& figure, const std::vector<std::pair<std::string, std::string>>& factors,
                          bool allow_panels) {
  std::vector<std::string> firsts, seconds;
  std::size_t factored = 0;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    if (figure.series[i].always_in_legend) continue;
    if (factored >= factors.size()) return false;
    firsts.push_back(factors[factored].first);
    seconds.push_back(factors[factored].second);
    ++factored;
  }
  if (factored != factors.size() || !figure.panels.empty()) return false;
  const auto distinct = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end(), [](const std::string& a, const std::string& b) { return natural_less(a, b); });
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  const std::vector<std::string> dash_values = distinct(firsts), colour_values = distinct(seconds);
  // Many values of one numeric key ("l=0.1" ... "l=10"): a ramp in their order.
  const auto one_numeric_key = [&] {
    const std::size_t eq = colour_values.back().find('=');
    if (eq == std::string::npos) return false;
    const std::string key = colour_values.back().substr(0, eq + 1);
    return std::all_of(colour_values.begin(), colour_values.end(), [&](const std::string& v) {
      if (v.empty()) return true;  // a method that reads none of the axes: black
      char* end = nullptr;
      const std::string number = v.substr(std::min(v.size(), key.size()));
      (void)std::strtod(number.c_str(), &end);
      return v.rfind(key, 0) == 0 && !number.empty() && end == number.c_str() + number.size();
    });
  };
  const bool ramp = colour_values.size() > kSeriesColourCount && one_numeric_key();
  if (dash_values.size() < 2 || colour_values.size() < 2 || dash_values.size() > kDashCount ||
      (colour_values.size() > kSeriesColourCount && !ramp)) {
    return false;
  }
  std::size_t always = 0;
  for (const Series& s : figure.series) always += s.always_in_legend;
  // One plot while it stays readable: at most kMaxCurvesPerPanel curves and legend entries
  // (a ramp may colour more curves, its legend sampling it); else small multiples, one
  // panel per first value, each series its own colour and dash there.
  const std::size_t colour_entries = std::min<std::size_t>(colour_values.size(), ramp ? 2 : colour_values.size());
  const bool one_plot = !allow_panels || ((factored <= kMaxCurvesPerPanel || ramp) &&
                                          dash_values.size() + colour_entries + always <= kMaxCurvesPerPanel);
  const std::size_t first_value = colour_values.front().empty() ? 1 : 0;  // "" sorts first
  const auto ramp_at = [&](std::size_t c) {
    if (c < first_value) return std::string("#000000");
    return ramp_colour(static_cast<double>(c - first_value) /
                       static_cast<double>(std::max<std::size_t>(1, colour_values.size() - 1 - first_value)));
  };
  const auto position = [](const std::vector<std::string>& values, const std::string& v) {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
  };
  // A ramp's legend samples it: first and last included, as many as the legend has room for.
  const auto colour_legend = [&](std::size_t room, bool own_dash) {
    std::vector<LegendEntry> entries;
    const std::size_t count = colour_values.size() - first_value;
    const std::size_t samples = ramp ? std::max<std::size_t>(2, std::min(room, count)) : colour_values.size();
    for (std::size_t sample = 0; sample < samples; ++sample) {
      const std::size_t c = ramp ? first_value + sample * (count - 1) / (samples - 1) : sample;
      if (colour_values[c].empty()) continue;
      entries.push_back({colour_values[c], ramp ? ramp_at(c) : series_colour(c),
                         own_dash ? series_dash(c) : std::string("1"), 0});
    }
    return entries;
  };
  bool markers = false;
  for (const Series& s : figure.series) markers |= !s.always_in_legend && s.style != "lines";
  if (!one_plot) {
    std::vector<GnuplotFigure> panels(dash_values.size(), frame_of(figure));
    for (std::size_t d = 0; d < dash_values.size(); ++d) {
      panels[d].title = dash_values[d];
      for (Series s : figure.series) {
        if (!s.always_in_legend) continue;
        s.colour = "#000000";  // black in every panel, as in the legend
        s.style_index = 0;
        panels[d].series.push_back(std::move(s));
      }
    }
    std::size_t k = 0;
    for (Series s : figure.series) {
      if (s.always_in_legend) continue;
      const std::size_t colour = position(colour_values, seconds[k]);
      s.style_index = static_cast<int>(colour);  // its colour and its dash
      s.colour = ramp ? ramp_at(colour) : "";
      s.point_type = series_point_type(colour);
      panels[position(dash_values, firsts[k])].series.push_back(std::move(s));
      ++k;
    }
    figure.legend = colour_legend(kMaxCurvesPerPanel - always, true);
    for (LegendEntry& e : figure.legend) {
      const std::size_t c = position(colour_values, e.title);
      e.dash = series_dash(c);
      e.point_type = markers ? series_point_type(c) : 0;
    }
    // The failures' marks keep their entry, in the figure's legend.
    for (const Series& s : figure.series) {
      if (s.always_in_legend) figure.legend.push_back({s.title, "#000000", "1", s.style == "lines" ? 0 : s.point_type});
    }
    figure.series.clear();
    figure.panels = std::move(panels);
    return true;
  }
  std::size_t k = 0;
  for (Series& s : figure.series) {
    if (s.always_in_legend) continue;
    const std::size_t dash = position(dash_values, firsts[k]), colour = position(colour_values, seconds[k]);
    s.style_index = style_index(ramp ? 0 : colour, dash);
    s.colour = ramp ? ramp_at(colour) : "";
    s.point_type = series_point_type(dash);
    ++k;
  }
  figure.legend.clear();
  // A first value whose series have no second one (a method reading none of those axes)
  // shows its own colour; the others a neutral grey, their colours being the second factor's.
  const std::size_t no_second = position(colour_values, "");
  for (std::size_t d = 0; d < dash_values.size(); ++d) {
    bool only_unlabelled = no_second < colour_values.size();
    for (std::size_t i = 0; i < firsts.size(); ++i) {
      if (firsts[i] == dash_values[d] && !seconds[i].empty()) only_unlabelled = false;
    }
    const std::string own = ramp ? ramp_at(no_second) : series_colour(no_second);
    figure.legend.push_back({dash_values[d], only_unlabelled ? own : "#555555",
                             series_dash(static_cast<std::size_t>(style_index(0, d))), markers ? series_point_type(d) : 0});
  }
  const std::size_t used = always + dash_values.size();
  for (LegendEntry& e : colour_legend(used < kMaxCurvesPerPanel ? kMaxCurvesPerPanel - used : 2, false)) {
    figure.legend.push_back(std::move(e));
  }
  return true;
}

bool apply_ramp_style(GnuplotFigure& figure) {
  if (!figure.panels.empty() || !figure.legend.empty()) return false;
  std::vector<Series*> curves;
  std::string key;
  for (Series& s : figure.series) {
    if (s.always_in_legend) continue;
    if (s.style == "image" || s.style == "cells" || !s.colour.empty()) return false;
    const std::size_t eq = s.title.find('=');
    if (eq == std::string::npos || eq == 0) return false;
    if (key.empty()) key = s.title.substr(0, eq);
    if (s.title.compare(0, eq, key) != 0 || eq != key.size()) return false;
    const std::string number = s.title.substr(eq + 1);
    char* end = nullptr;
    (void)std::strtod(number.c_str(), &end);
    if (number.empty() || end != number.c_str() + number.size()) return false;
    curves.push_back(&s);
  }
  std::size_t always = 0;
  for (const Series& s : figure.series) always += s.always_in_legend;
  if (curves.size() + always <= kMaxCurvesPerPanel || always + 2 > kMaxCurvesPerPanel) return false;
  std::vector<std::string> values;
  for (const Series* s : curves) values.push_back(s->title);
  std::sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) { return natural_less(a, b); });
  values.erase(std::unique(values.begin(), values.end()), values.end());
  if (values.size() < 2) return false;
  const auto rank = [&](const std::string& v) {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), v) - values.begin());
  };
  const auto colour_of = [&](std::size_t r) {
    return ramp_colour(static_cast<double>(r) / static_cast<double>(values.size() - 1));
  };
  for (Series* s : curves) {
    const std::size_t r = rank(s->title);
    s->colour = colour_of(r);
    s->style_index = static_cast<int>(r);  // the dash cycles with the value
    if (s->style != "lines") s->point_type = series_point_type(r);
  }
  const std::size_t samples = std::min(values.size(), kMaxCurvesPerPanel - always);
  for (std::size_t k = 0; k < samples; ++k) {
    const std::size_t r = k * (values.size() - 1) / (samples - 1);
    const Series* shown = *std::find_if(curves.begin(), curves.end(), [&](const Series* c) { return c->title == values[r]; });
    figure.legend.push_back({values[r], colour_of(r), series_dash(r), shown->style == "lines" ? 0 : shown->point_type});
  }
  return true;
}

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

std::vector<std::string> keys_used_by(std::string_view scenario, std::string_view method,
                                      const std::vector<std::string>& keys) {
  for (const auto& s : scenario_registry()) {
    if (s->name() != scenario) continue;
    std::vector<std::string> used;
    for (const std::string& key : keys) {
      if (s->uses_parameter(method, key)) used.push_back(key);
    }
    return used;
  }
  return keys;
}

std::string signal_label(std::string_view family, std::string_view signal) {
  std::string unit;
  if (family == "pendubot") unit = signal == "u" ? "N m" : (signal == "theta1" || signal == "theta2") ? "rad" : "";
  if (family == "disturbance" && signal == "w_hat") unit = "rad/s";
  return unit.empty() ? std::string(signal) : std::string(signal) + " (" + unit + ")";
}

std::string signal_title(std::string_view family, std::string_view signal) {
  static constexpr std::pair<std::string_view, std::string_view> kNames[] = {
      {"y", "Output"},          {"e", "Error"},     {"u", "Control input"},          {"c", "Compensation"},
      {"d", "Disturbance"},     {"w_hat", "Frequency estimate"}, {"theta1", "Link 1 angle"},
      {"theta2", "Link 2 angle"}};
  std::string name;
  for (const auto& [key, words] : kNames) {
    if (key == signal) name = std::string(words);
  }
  if (family == "pendubot" && signal == "u") name = "Torque";
  return (name.empty() ? std::string() : name + " ") + std::string(signal) + "(t)";
}

std::string metric_title(std::string_view label) {
  std::string title(label.substr(0, label.find(" (")));
  if (!title.empty() && title[0] >= 'a' && title[0] <= 'z') title[0] = static_cast<char>(title[0] - 'a' + 'A');
  return title;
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
