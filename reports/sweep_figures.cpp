#include "reports/sweep_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "reports/figure_style.hpp"
#include "reports/text_encoding.hpp"
#include "storage/schema.hpp"

namespace ctrlsweep::reports {
namespace {

constexpr std::size_t kMaxSeries = 12;
// Above this many points a metric-vs-axis figure shows, per method, the mean and the
// range (min, max) at each axis value instead of every point.
constexpr std::size_t kMaxScatter = 5000;

// For each method of the sweep, the keys (of `keys`) that its points read.
std::map<std::string, std::vector<std::string>> keys_used_by_method(const SweepInfo& sweep,
                                                                   const std::vector<std::string>& keys) {
  std::map<std::string, std::vector<std::string>> used;
  for (const auto& m : sweep.grid["methods"]) used[m.get<std::string>()] = keys_used_by(sweep.scenario, m.get<std::string>(), keys);
  return used;
}

double axis_value(const PointRow& p, const std::string& key) {
  return p.grid.contains(key) && p.grid[key].is_number() ? p.grid[key].get<double>() : NAN;
}

GnuplotFigure metric_vs_axis(const SweepInfo& sweep, const std::vector<PointRow>& points, std::size_t metric,
                             const std::pair<std::string, std::string>& label, const std::string& axis) {
  GnuplotFigure f;
  f.name = figure_stem(sweep.name, label.first + "-vs-" + axis);
  f.title = fmt::format("{} against {}", metric_title(label.second), axis);
  f.xlabel = axis_label(sweep.scenario, axis);
  f.ylabel = label.second;
  // Series: the method and every other axis, unless that makes too many.
  std::vector<std::string> others;
  for (const auto& a : sweep.grid["axes"]) {
    if (a["key"] != axis) others.push_back(a["key"].get<std::string>());
  }
  // A method's series name only the other axes it reads ("none" has no kp).
  const std::map<std::string, std::vector<std::string>> used_others = keys_used_by_method(sweep, others);
  const auto others_of = [&](const PointRow& p) {
    const auto used = used_others.find(p.method);
    return grid_label(p.grid, used != used_others.end() ? used->second : others);
  };
  const auto group_of = [&](const PointRow& p, bool with_others) {
    std::string g = p.method;
    const std::string other_values = with_others ? others_of(p) : "";
    if (!other_values.empty()) g += " (" + other_values + ")";
    return g;
  };
  std::set<std::string> groups, methods, other_labels;
  for (const auto& p : points) {
    groups.insert(group_of(p, true));
    methods.insert(p.method);
    other_labels.insert(others_of(p));
  }
  // Method by dash and marker, the other axes by colour (apply_factored_style) allows
  // more series than one colour and legend entry each.
  const bool factorable = methods.size() > 1 && other_labels.size() > 1 && methods.size() <= kDashCount &&
                          other_labels.size() <= kSeriesColourCount;
  const bool with_others = groups.size() <= (factorable ? 2 * kMaxSeries : kMaxSeries);
  std::map<std::string, std::pair<std::string, std::string>> factors_of;  // group -> (method, other axes)
  std::map<std::string, Series> series;
  std::map<std::string, Series> failures;
  std::map<std::string, std::size_t> failure_counts;  // the crosses may be merged, the counts not
  double y_max = -INFINITY, y_min = INFINITY;
  for (const auto& p : points) {
    const double y = p.metrics[metric];
    if (p.status == "ok" && std::isfinite(y)) {
      y_max = std::max(y_max, y);
      y_min = std::min(y_min, y);
    }
  }
  if (!std::isfinite(y_max)) y_max = 1.0, y_min = 0.0;
  // A positive metric spanning more than two decades is drawn on a log axis: on a linear
  // one the small values flatten onto zero (an overshoot from 25 % down to 1e-5 %, a
  // residual from 1e-3 up to 4.6e5). The failed points' crosses sit just above the top.
  f.log_y = y_min > 0.0 && y_max / y_min > 100.0;
  const double top = f.log_y ? y_max * std::pow(y_max / y_min, 0.05) : y_max + 0.05 * std::max(y_max - y_min, 1e-12);
  for (const auto& p : points) {
    const double x = axis_value(p, axis), y = p.metrics[metric];
    if (p.status != "ok" || !std::isfinite(y)) {
      Series& s = failures[p.status];
      ++failure_counts[p.status];
      s.style = "points";
      s.point_type = 2;
      s.always_in_legend = true;
      s.rows.push_back({x, top});
      continue;
    }
    const std::string g = group_of(p, with_others);
    factors_of[g] = {p.method, with_others ? others_of(p) : ""};
    Series& s = series[g];
    s.title = g;
    s.style = with_others ? "linespoints" : "points";
    s.rows.push_back({x, y});
  }
  const bool aggregate = !with_others && points.size() > kMaxScatter;
  // Numeric order of the legend ("tau=3.16" before "tau=10"), methods first.
  std::vector<std::string> order;
  for (const auto& entry : series) order.push_back(entry.first);
  std::sort(order.begin(), order.end(), [](const std::string& a, const std::string& b) { return natural_less(a, b); });
  int group_index = 0;
  std::vector<std::pair<std::string, std::string>> factors;
  for (const std::string& g : order) {
    Series& s = series[g];
    std::sort(s.rows.begin(), s.rows.end());
    if (!aggregate) {
      // A marker per method, so that one method's points drawn over another's (didf
      // under didf_averaged) stay visible.
      s.point_type = series_point_type(sweep.method_index(factors_of[g].first));
      f.series.push_back(s);
      factors.push_back(factors_of[g]);
      continue;
    }
    // Mean and range of one method share its colour: solid mean, dashed bounds.
    const int colour = group_index++;
    Series mean{g + ": mean", "linespoints", {}, 7, colour},
        low{g + ": min", "lines", {}, 7, colour + static_cast<int>(kSeriesColourCount)},
        high{g + ": max", "lines", {}, 7, colour + 2 * static_cast<int>(kSeriesColourCount)};  // its own dash
    for (std::size_t i = 0; i < s.rows.size();) {
      std::size_t j = i;
      double sum = 0.0, lo = INFINITY, hi = -INFINITY;
      for (; j < s.rows.size() && s.rows[j][0] == s.rows[i][0]; ++j) {
        sum += s.rows[j][1];
        lo = std::min(lo, s.rows[j][1]);
        hi = std::max(hi, s.rows[j][1]);
      }
      mean.rows.push_back({s.rows[i][0], sum / static_cast<double>(j - i)});
      low.rows.push_back({s.rows[i][0], lo});
      high.rows.push_back({s.rows[i][0], hi});
      i = j;
    }
    f.series.push_back(std::move(mean));
    f.series.push_back(std::move(low));
    f.series.push_back(std::move(high));
  }
  if (aggregate) {
    // One cross per axis value and status, however many points failed there.
    for (auto& [status, s] : failures) {
      std::sort(s.rows.begin(), s.rows.end());
      s.rows.erase(std::unique(s.rows.begin(), s.rows.end()), s.rows.end());
    }
  }
  for (auto& [status, s] : failures) {
    s.title = fmt::format("{}: {} point(s), at the top", status, failure_counts[status]);
    f.series.push_back(s);
  }
  if (!aggregate && with_others) (void)apply_factored_style(f, factors);
  const auto values = sweep.grid["axes"];
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& a : values) {
    if (a["key"] != axis) continue;
    for (const auto& v : a["values"]) lo = std::min(lo, v.get<double>()), hi = std::max(hi, v.get<double>());
  }
  std::vector<double> axis_values;
  for (const auto& a : values) {
    if (a["key"] != axis) continue;
    for (const auto& v : a["values"]) axis_values.push_back(v.get<double>());
  }
  f.log_x = log_spaced(axis_values) || (lo > 0 && hi / lo > 50);
  // The axis ends where the grid does (a twelfth of a decade beyond), not at the next decade.
  if (f.log_x && lo > 0.0 && hi > lo) f.extra.push_back(fmt::format("set xrange [{:.10g}:{:.10g}]", lo / 1.2, hi * 1.2));
  // What this run shows: the extremes of the metric, where they occur.
  const PointRow* best = nullptr;
  const PointRow* worst = nullptr;
  for (const auto& p : points) {
    if (p.status != "ok" || !std::isfinite(p.metrics[metric])) continue;
    if (!best || p.metrics[metric] < best->metrics[metric]) best = &p;
    if (!worst || p.metrics[metric] > worst->metrics[metric]) worst = &p;
  }
  std::string extremes;
  if (best && best->metrics[metric] == worst->metrics[metric]) {
    extremes = fmt::format(" The same at every ok point: {:.4g}.", best->metrics[metric]);
  } else if (best) {
    extremes = fmt::format(" Lowest {:.4g} ({}, {} = {:.4g}); highest {:.4g} ({}, {} = {:.4g}).", best->metrics[metric],
                           best->method, axis, axis_value(*best, axis), worst->metrics[metric], worst->method, axis,
                           axis_value(*worst, axis));
  }
  f.caption = fmt::format("{} {} against {}{}; {} ok, {} failed{}.{}", label.first,
                          aggregate ? "(mean and range over the other axes, per method)" : "of every stored point",
                          axis, f.log_y ? " (log scale: the values span more than two decades)" : "", sweep.ok,
                          sweep.failed, failures.empty() ? "" : " (failed points are the crosses at the top)", extremes);
  return f;
}

GnuplotFigure heat_map(const SweepInfo& sweep, const std::vector<PointRow>& points, const std::string& method,
                       const std::pair<std::string, std::string>& label, const std::string& x_axis,
                       const std::string& y_axis) {
  GnuplotFigure f;
  f.name = figure_stem(sweep.name, label.first + "-map-" + method);
  f.title = fmt::format("{} over ({}, {}): {}", metric_title(label.second), x_axis, y_axis, method);
  f.xlabel = axis_label(sweep.scenario, x_axis);
  f.ylabel = axis_label(sweep.scenario, y_axis);
  f.zlabel = label.second;
  // One cell per grid point, its edges halfway to the neighbouring values (geometric
  // halfway on a log-spaced axis), so an uneven grid is drawn as it is.
  const auto values_of = [&](const std::string& key) {
    std::vector<double> v;
    for (const auto& a : sweep.grid["axes"]) {
      if (a["key"] != key) continue;
      for (const auto& x : a["values"]) v.push_back(x.get<double>());
    }
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  };
  const std::vector<double> xs = values_of(x_axis), ys = values_of(y_axis);
  f.log_x = log_spaced(xs);
  f.log_y = log_spaced(ys);
  const auto edges = [](const std::vector<double>& v, double x, bool log) {
    const auto it = std::lower_bound(v.begin(), v.end(), x);
    const std::size_t i = static_cast<std::size_t>(it - v.begin());
    const auto mid = [&](double a, double b) { return log ? std::sqrt(a * b) : 0.5 * (a + b); };
    if (v.size() < 2 || i >= v.size()) return std::pair<double, double>{x - 0.5, x + 0.5};
    const double lo = i > 0 ? mid(v[i - 1], v[i]) : (log ? v[0] * v[0] / mid(v[0], v[1]) : v[0] - (mid(v[0], v[1]) - v[0]));
    const double hi = i + 1 < v.size() ? mid(v[i], v[i + 1])
                                       : (log ? v[i] * v[i] / mid(v[i - 1], v[i]) : v[i] + (v[i] - mid(v[i - 1], v[i])));
    return std::pair<double, double>{lo, hi};
  };
  Series s;
  s.title = method;
  s.style = "cells";
  Series failed;
  failed.style = "points";
  failed.point_type = 2;
  failed.always_in_legend = true;
  for (const auto& p : points) {
    if (p.method != method) continue;
    const double x = axis_value(p, x_axis), y = axis_value(p, y_axis);
    const auto [x_lo, x_hi] = edges(xs, x, f.log_x);
    const auto [y_lo, y_hi] = edges(ys, y, f.log_y);
    s.rows.push_back({x, y, p.status == "ok" ? p.metrics[0] : NAN, x_lo, x_hi, y_lo, y_hi});
    if (p.status != "ok") failed.rows.push_back({x, y});
  }
  std::sort(s.rows.begin(), s.rows.end());
  if (!xs.empty() && !ys.empty()) {
    f.extra.push_back(fmt::format("set xrange [{:.10g}:{:.10g}]", edges(xs, xs.front(), f.log_x).first,
                                  edges(xs, xs.back(), f.log_x).second));
    f.extra.push_back(fmt::format("set yrange [{:.10g}:{:.10g}]", edges(ys, ys.front(), f.log_y).first,
                                  edges(ys, ys.back(), f.log_y).second));
  }
  f.series.push_back(s);
  if (!failed.rows.empty()) {
    failed.title = fmt::format("failed: {} point(s)", failed.rows.size());
    f.series.push_back(failed);
  }
  f.caption = fmt::format("{} of {} over the ({}, {}) grid; failed points are blank and crossed.", label.first, method,
                          x_axis, y_axis);
  return f;
}

// One figure per signal, and per combination of the sweep's text axes (e.g. one per base
// polynomial or injection sign) when there are few, so that a diverging run does not
// flatten the others and each family of step responses has its own plot.
std::vector<GnuplotFigure> trace_figures(const storage::Database& db, const SweepInfo& sweep,
                                         const SeriesFilter& filter) {
  // kMaxShared: above this many curves of several methods, small multiples (below).
  constexpr std::size_t kMaxCurves = 24, kMaxGroups = 8, kMaxShared = 8;
  struct Curve {
    std::string label, group, method;
    std::string identity;  // the values of what the curve's method reads: equal means the same run
    nlohmann::json grid;
    std::vector<std::vector<double>> rows;
    double k = NAN;  // the point's k, when k is an axis
    bool hidden = false;  // left out by the reader's --show
  };
  // Theorem 1 predicts y'(t) = y(k t) under pulsatance scaling: such a family is also drawn
  // against k t, where the claim is that the curves coincide.
  bool pulsatance_family = false;
  if (sweep.family == "transient") {
    bool k_axis = false;
    for (const auto& a : sweep.grid["axes"]) k_axis = k_axis || a["key"] == "k";
    storage::Statement scaling = db.prepare(
        "SELECT count(*) = sum(scaling = 'pulsatance') AND count(*) > 0 FROM v_transient WHERE sweep = ?");
    scaling.bind(1, sweep.name);
    pulsatance_family = k_axis && scaling.step() && scaling.column_int(0) == 1;
  }
  std::map<std::string, std::map<std::int64_t, Curve>> by_signal;  // signal -> point -> curve
  storage::Statement s = db.prepare(fmt::format(
      "SELECT t.point_index, t.signal, t.t, t.value, p.params FROM traces AS t JOIN {} AS p "
      "ON p.row_id = t.sweep_id * 4294967296 + t.point_index WHERE t.sweep_id = ? "
      "ORDER BY t.signal, t.point_index, t.sample",
      storage::results_table(parse_family(sweep.family))));
  s.bind(1, sweep.id);
  const std::vector<std::string> group_keys = sweep.text_axes();
  // Labels name what varies: the method only when the sweep has several, and of the
  // other axes those the curve's method reads.
  const std::string method_key = sweep.grid["method_parameter"];
  const bool several_methods = sweep.grid["methods"].size() > 1;
  std::vector<std::string> axis_keys;
  for (const auto& a : sweep.grid["axes"]) {
    if (std::find(group_keys.begin(), group_keys.end(), a["key"].get<std::string>()) == group_keys.end()) {
      axis_keys.push_back(a["key"]);
    }
  }
  const std::map<std::string, std::vector<std::string>> used_keys = keys_used_by_method(sweep, axis_keys);
  const auto used_by = [&](const Curve& c) -> const std::vector<std::string>& {
    const auto it = used_keys.find(c.method);
    return it != used_keys.end() ? it->second : axis_keys;
  };
  // The axes every method reads (w_d in a comparison of methods): what small multiples
  // split by, so that each figure compares the methods at one value.
  std::vector<std::string> facet_keys;
  for (const std::string& key : axis_keys) {
    bool everyone = true;
    for (const auto& [method, keys] : used_keys) everyone = everyone && std::find(keys.begin(), keys.end(), key) != keys.end();
    if (everyone) facet_keys.push_back(key);
  }
  // "method=didf, kp=-2": the method when there are several, then the axes the curve's
  // method reads, less those its figure is one value of.
  const auto label_of = [&](const Curve& c, const std::vector<std::string>& excluded) {
    std::vector<std::string> keys;
    for (const std::string& key : used_by(c)) {
      if (std::find(excluded.begin(), excluded.end(), key) == excluded.end()) keys.push_back(key);
    }
    const std::string axes_label = grid_label(c.grid, keys);
    return several_methods ? grid_label(c.grid, {method_key}) + (axes_label.empty() ? "" : ", " + axes_label) : axes_label;
  };
  while (s.step()) {
    auto& curves = by_signal[s.column_text(1)];
    const std::int64_t point = s.column_int(0);
    const bool first_sample = !curves.contains(point);
    Curve& curve = curves[point];
    if (first_sample) {
      curve.grid = parse_stored_json(s.column_text(4), fmt::format("{}: sweep '{}', point {}: its parameters",
                                                                   db.path(), sweep.name, point));
      curve.hidden = !filter.keeps(curve.grid);
      if (curve.grid.contains(method_key) && curve.grid[method_key].is_string()) curve.method = curve.grid[method_key];
      curve.label = label_of(curve, {});
      curve.group = grid_label(curve.grid, group_keys);
      nlohmann::json read = {{method_key, curve.grid.value(method_key, nlohmann::json())}};
      for (const std::string& key : group_keys) read[key] = curve.grid.value(key, nlohmann::json());
      for (const std::string& key : used_by(curve)) read[key] = curve.grid.value(key, nlohmann::json());
      curve.identity = read.dump();
      if (curve.grid.contains("k") && curve.grid["k"].is_number()) curve.k = curve.grid["k"].get<double>();
    }
    if (!curve.hidden) curve.rows.push_back({s.column_double(2), s.is_null(3) ? NAN : s.column_double(3)});
  }
  std::vector<GnuplotFigure> figures;
  for (auto& [signal, curves] : by_signal) {
    std::map<std::string, std::vector<Curve*>> groups;
    for (auto& [point, curve] : curves) {
      // A signal a method does not have is left out: all NaN, or, for the frequency
      // estimate, held at its initial value by a method that estimates no frequency.
      const bool any = std::any_of(curve.rows.begin(), curve.rows.end(), [](const auto& r) { return std::isfinite(r[1]); });
      const bool constant = std::all_of(curve.rows.begin(), curve.rows.end(),
                                        [&](const auto& r) { return r[1] == curve.rows.front()[1]; });
      if (!curve.hidden && any && !(signal == "w_hat" && constant)) groups[curve.group].push_back(&curve);
    }
    // Points that differ only in parameters their method does not read (`none` at every
    // kp) are one run: drawn once.
    for (auto& [g, members] : groups) {
      std::set<std::string> seen;
      std::erase_if(members, [&](const Curve* c) { return !seen.insert(c->identity).second; });
    }
    if (groups.size() > kMaxGroups) {  // one figure, the text axes in the labels
      std::vector<Curve*> all;
      for (auto& [g, members] : groups) {
        for (Curve* c : members) c->label += (c->label.empty() ? "" : ", ") + c->group;
        all.insert(all.end(), members.begin(), members.end());
      }
      groups = {{"", all}};
    }
    // Small multiples: several methods over more than kMaxShared curves are one figure per
    // value of the axes they all read, each comparing the methods at that value.
    std::set<std::string> faceted;
    std::map<std::string, std::string> facet_parent;  // panel group -> the figure's group
    const std::size_t text_groups = groups.size();
    if (several_methods && !facet_keys.empty()) {
      std::map<std::string, std::vector<Curve*>> split;
      for (auto& [g, members] : groups) {
        std::map<std::string, std::vector<Curve*>> parts;
        for (Curve* c : members) parts[grid_label(c->grid, facet_keys)].push_back(c);
        if (members.size() <= kMaxShared || parts.size() < 2 || parts.size() > kMaxGroups) {
          split[g] = members;
          continue;
        }
        for (auto& [facet, part] : parts) {
          const std::string name = g.empty() ? facet : g + ", " + facet;
          for (Curve* c : part) c->label = label_of(*c, facet_keys);
          split[name] = std::move(part);
          faceted.insert(name);
          facet_parent[name] = g;
        }
      }
      groups = std::move(split);
    }
    std::map<std::string, std::vector<GnuplotFigure>> panels;  // the figure's group -> its panels
    struct Ranges {
      double low = INFINITY, high = -INFINITY, t_end = 0.0;
    };
    std::map<std::string, Ranges> panel_ranges;  // shared by a figure's panels
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> panel_factors;  // in panel order
    for (auto& [group, members] : groups) {
      const bool panel = faceted.contains(group);
      const std::vector<std::string> excluded = panel ? facet_keys : std::vector<std::string>{};
      GnuplotFigure f;
      f.name = figure_stem(sweep.name, "trace-" + signal + (groups.size() > 1 ? "-" + group : ""));
      f.title = signal_title(sweep.family, signal) + (group.empty() ? "" : " (" + group + ")");
      f.xlabel = "t (s)";
      f.ylabel = signal_label(sweep.family, signal);
      std::stable_sort(members.begin(), members.end(),
                       [](const Curve* a, const Curve* b) { return natural_less(a->label, b->label); });
      // At most kMaxCurves, evenly spread (first and last kept).
      const std::size_t n = members.size(), shown = std::min(n, kMaxCurves);
      double peak = 0.0, peak_t = 0.0;
      std::string peak_of;
      std::vector<double> all_values;
      std::vector<std::vector<std::vector<double>>> shown_rows;
      std::vector<const Curve*> shown_curves;
      for (std::size_t k = 0; k < shown; ++k) {
        const Curve& c = *members[shown == 1 ? 0 : k * (n - 1) / (shown - 1)];
        for (const auto& row : c.rows) {
          if (std::isfinite(row[1]) && std::abs(row[1]) > peak) peak = std::abs(row[1]), peak_t = row[0], peak_of = c.label;
          all_values.push_back(row[1]);
        }
        shown_rows.push_back(c.rows);
        f.series.push_back(Series{c.label, "lines", c.rows, 7, -1});
        shown_curves.push_back(&c);
      }
      // Two factors, two styles: the method (or, with one method, the axis of fewest
      // values) by dash, the rest by colour, each value once in the legend.
      std::vector<std::pair<std::string, std::string>> factors;
      std::string dash_key;
      if (!several_methods) {
        std::size_t fewest = SIZE_MAX;
        for (const std::string& key : axis_keys) {
          std::set<std::string> values;
          for (const Curve* c : shown_curves) values.insert(grid_label(c->grid, {key}));
          if (values.size() > 1 && values.size() < fewest) fewest = values.size(), dash_key = key;
        }
      }
      for (const Curve* c : shown_curves) {
        std::vector<std::string> rest;
        for (const std::string& key : used_by(*c)) {
          if (key != dash_key && std::find(excluded.begin(), excluded.end(), key) == excluded.end()) rest.push_back(key);
        }
        factors.emplace_back(several_methods ? c->method : grid_label(c->grid, {dash_key}), grid_label(c->grid, rest));
      }
      // A panel is styled with the others of its figure, below; a figure of its own when
      // it is complete (styling may make it small multiples).
      if (panel) {
        panel_factors[facet_parent[group]].insert(panel_factors[facet_parent[group]].end(), factors.begin(), factors.end());
      }
      // The range of the settled behaviour: a start-up spike of one sample does not set
      // the scale, and the time axis ends once every curve has settled.
      const TraceRange range = trace_range(all_values);
      f.extra.push_back(fmt::format("set yrange [{:.10g}:{:.10g}]", range.low, range.high));
      // A step response's final value and its 2 % settling band, where the curves share
      // one final value (a unit DC gain: every transient design, the Pendubot's theta1).
      std::vector<std::string> band;
      const bool step_response = (sweep.family == "transient" && signal == "y") || (sweep.family == "pendubot" && signal == "theta1");
      if (step_response && !shown_rows.empty()) {
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& rows : shown_rows) {
          if (!rows.empty()) lo = std::min(lo, rows.back()[1]), hi = std::max(hi, rows.back()[1]);
        }
        const double final_value = 0.5 * (lo + hi);
        if (std::isfinite(final_value) && final_value != 0.0 && hi - lo <= 1e-3 * std::abs(final_value)) {
          for (const double level : {0.98, 1.02}) {
            band.push_back(fmt::format("set arrow from graph 0, first {0:.10g} to graph 1, first {0:.10g} nohead back "
                                       "lc rgb '#888888' dt 3",
                                       level * final_value));
          }
          band.push_back(fmt::format("set arrow from graph 0, first {0:.10g} to graph 1, first {0:.10g} nohead back "
                                     "lc rgb '#555555' dt 2",
                                     final_value));
          band.push_back(fmt::format("set label {} at graph 0.98, first {:.10g} right offset 0,-0.9 font ',9' tc rgb "
                                     "'#555555'",
                                     gnuplot_enhanced_string(fmt::format("final value {:.4g}, band ±2 %", final_value)),
                                     0.98 * final_value));
        }
      }
      f.extra.insert(f.extra.end(), band.begin(), band.end());
      double t_end = 0.0;
      for (const auto& rows : shown_rows) {
        if (!rows.empty()) t_end = std::max(t_end, rows.back()[0]);
      }
      const double settled = settled_time(shown_rows);
      if (t_end > 0.0 && settled < 0.8 * t_end) f.extra.push_back(fmt::format("set xrange [0:{:.10g}]", 1.25 * settled));
      if (range.clipped) f.clipped = "the vertical range shows the settled behaviour";
      if (t_end > 0.0 && settled < 0.8 * t_end) {
        f.clipped += (f.clipped.empty() ? "" : "; ") + std::string("the time axis ends once every curve has settled");
      }
      f.caption = fmt::format("Stored time series of {}{} ({} of {} point(s)); the largest |{}| is {:.4g} at t = {:.4g} s ({}){}{}.",
                              signal, group.empty() ? "" : " for " + group, shown, n, signal, peak, peak_t, peak_of,
                              range.clipped ? "; the vertical range shows the settled behaviour and clips that peak" : "",
                              t_end > 0.0 && settled < 0.8 * t_end
                                  ? fmt::format("; shown to t = {:.3g} s, after which every curve stays within 2 % of "
                                                "its final value (stored to {:.3g} s)",
                                                1.25 * settled, t_end)
                                  : "");
      if (pulsatance_family && signal == "y") {
        GnuplotFigure normalised = f;
        normalised.name = figure_stem(sweep.name, "trace-" + signal + "-normalised-time" + (groups.size() > 1 ? "-" + group : ""));
        normalised.title = "Output y against k t" + (group.empty() ? "" : " (" + group + ")");
        normalised.xlabel = "k t (s)";
        normalised.extra = {f.extra.front()};  // the same vertical range and band, its own time range
        normalised.extra.insert(normalised.extra.end(), band.begin(), band.end());
        double kt_settled = 0.0;
        std::vector<std::vector<std::vector<double>>> scaled_rows;
        for (std::size_t k = 0; k < shown; ++k) {
          const Curve& c = *members[shown == 1 ? 0 : k * (n - 1) / (shown - 1)];
          Series& series = normalised.series[k];
          for (auto& row : series.rows) row[0] *= std::isfinite(c.k) ? c.k : 1.0;
          scaled_rows.push_back(series.rows);
        }
        kt_settled = settled_time(scaled_rows);
        normalised.extra.push_back(fmt::format("set xrange [0:{:.10g}]", 1.25 * kt_settled));
        normalised.caption = fmt::format(
            "The same responses against k t: Theorem 1 (pulsatance scaling a'_i = k^(n-i) a_i) predicts y'(t) = "
            "y(k t), so the curves should lie on one another ({} of {} point(s)).",
            shown, n);
        (void)apply_factored_style(f, factors);
        (void)apply_factored_style(normalised, factors);
        figures.push_back(std::move(f));
        figures.push_back(std::move(normalised));
      } else if (panel) {
        f.title = grid_label(members.front()->grid, facet_keys);
        Ranges& r = panel_ranges[facet_parent[group]];
        r.low = std::min(r.low, range.low);
        r.high = std::max(r.high, range.high);
        r.t_end = std::max(r.t_end, t_end > 0.0 && settled < 0.8 * t_end ? 1.25 * settled : t_end);
        panels[facet_parent[group]].push_back(std::move(f));
      } else {
        (void)apply_factored_style(f, factors);
        figures.push_back(std::move(f));
      }
    }
    for (auto& [parent, parts] : panels) {
      GnuplotFigure f;
      std::size_t curve_count = 0;
      std::vector<std::string> values;
      for (const GnuplotFigure& p : parts) curve_count += p.series.size(), values.push_back(p.title);
      std::stable_sort(parts.begin(), parts.end(),
                       [](const GnuplotFigure& a, const GnuplotFigure& b) { return natural_less(a.title, b.title); });
      std::stable_sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) { return natural_less(a, b); });
      f.name = figure_stem(sweep.name, "trace-" + signal + (text_groups > 1 ? "-" + parent : ""));
      f.title = fmt::format("{}{}, one panel per {}", signal_title(sweep.family, signal),
                            parent.empty() ? "" : " (" + parent + ")", fmt::join(facet_keys, ", "));
      f.xlabel = "t (s)";
      f.ylabel = signal_label(sweep.family, signal);
      f.caption = fmt::format(
          "Stored time series of {}{} as small multiples: one panel per value ({}), comparing the methods at that "
          "value, each method and value in the same style throughout ({} curve(s)); the panels share the ranges "
          "of the settled behaviour.",
          signal, parent.empty() ? "" : " for " + parent, fmt::join(values, "; "), curve_count);
      // Shared axes, so that panels compare by eye; one legend above the panels. The
      // panels are styled as one figure (their series in order, with their factors): a
      // method has the same dash and a value of the other axes the same colour in every
      // panel; with the method the only factor, a colour and dash per method.
      const Ranges& r = panel_ranges[parent];
      GnuplotFigure all;
      std::vector<std::size_t> first_of;  // each panel's first series in `all`
      for (GnuplotFigure& p : parts) {
        p.extra = {fmt::format("set yrange [{:.10g}:{:.10g}]", r.low, r.high)};
        if (r.t_end > 0.0) p.extra.push_back(fmt::format("set xrange [0:{:.10g}]", r.t_end));
        first_of.push_back(all.series.size());
        all.series.insert(all.series.end(), p.series.begin(), p.series.end());
      }
      const auto& factors = panel_factors[parent];
      if (!apply_factored_style(all, factors, false)) {
        std::set<std::string> listed;
        for (std::size_t i = 0; i < all.series.size(); ++i) {
          const std::size_t m = sweep.method_index(factors[i].first);
          all.series[i].style_index = style_index(m, m);
          if (listed.insert(factors[i].first).second) {
            all.legend.push_back({factors[i].first, series_colour(static_cast<std::size_t>(style_index(m, m))),
                                  series_dash(static_cast<std::size_t>(style_index(m, m))), 0});
          }
        }
        std::sort(all.legend.begin(), all.legend.end(),
                  [](const LegendEntry& a, const LegendEntry& b) { return natural_less(a.title, b.title); });
      }
      for (std::size_t p = 0; p < parts.size(); ++p) {
        for (std::size_t i = 0; i < parts[p].series.size(); ++i) parts[p].series[i] = all.series[first_of[p] + i];
      }
      f.legend = all.legend;
      f.panels = std::move(parts);
      figures.push_back(std::move(f));
    }
  }
  return figures;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> headline_metrics(const std::string& family) {
  if (family == "disturbance") return {{"attenuation_db", "attenuation (dB)"}, {"residual_amplitude", "residual amplitude"}};
  if (family == "transient") return {{"overshoot_pct", "overshoot (%)"}, {"settling_time", "settling time (s)"}};
  return {{"overshoot_pct", "theta1 overshoot (%)"}, {"peak_u", "peak |u|"}};
}

std::vector<GnuplotFigure> sweep_figures(const storage::Database& db, const SweepInfo& sweep,
                                         const SeriesFilter& filter) {
  const auto metrics = headline_metrics(sweep.family);
  std::vector<std::string> columns;
  for (const auto& m : metrics) columns.push_back(m.first);
  std::vector<PointRow> points = load_points(db, sweep, columns);
  std::erase_if(points, [&](const PointRow& p) { return !filter.keeps(p.grid); });
  std::vector<GnuplotFigure> figures;
  if (points.empty()) return figures;
  const std::vector<std::string> axes = sweep.numeric_axes();
  for (const auto& axis : axes) {
    for (std::size_t m = 0; m < metrics.size(); ++m) figures.push_back(metric_vs_axis(sweep, points, m, metrics[m], axis));
  }
  if (axes.size() == 2 && sweep.text_axes().empty()) {
    for (const auto& method : sweep.grid["methods"]) {
      figures.push_back(heat_map(sweep, points, method.get<std::string>(), metrics[0], axes[0], axes[1]));
    }
  }
  for (auto& f : trace_figures(db, sweep, filter)) figures.push_back(std::move(f));
  return figures;
}

}  // namespace ctrlsweep::reports
