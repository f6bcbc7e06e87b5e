#include "reports/sweep_figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <fmt/format.h>

namespace ctrlsweep::reports {
namespace {

constexpr std::size_t kMaxSeries = 12;
// Above this many points a metric-vs-axis figure shows, per method, the mean and the
// range (min, max) at each axis value instead of every point.
constexpr std::size_t kMaxScatter = 5000;

std::string stem(const std::string& sweep, const std::string& what) {
  std::string s = sweep + "-" + what;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return s;
}

double axis_value(const PointRow& p, const std::string& key) {
  return p.grid.contains(key) && p.grid[key].is_number() ? p.grid[key].get<double>() : NAN;
}

GnuplotFigure metric_vs_axis(const SweepInfo& sweep, const std::vector<PointRow>& points, std::size_t metric,
                             const std::pair<std::string, std::string>& label, const std::string& axis) {
  GnuplotFigure f;
  f.name = stem(sweep.name, label.first + "-vs-" + axis);
  f.title = fmt::format("{}: {} vs {}", sweep.name, label.first, axis);
  f.xlabel = axis;
  f.ylabel = label.second;
  // Series: the method and every other axis, unless that makes too many.
  std::vector<std::string> others;
  for (const auto& a : sweep.grid["axes"]) {
    if (a["key"] != axis) others.push_back(a["key"].get<std::string>());
  }
  const auto group_of = [&](const PointRow& p, bool with_others) {
    std::string g = p.method;
    if (with_others && !others.empty()) g += " (" + grid_label(p.grid, others) + ")";
    return g;
  };
  std::set<std::string> groups;
  for (const auto& p : points) groups.insert(group_of(p, true));
  const bool with_others = groups.size() <= kMaxSeries;
  std::map<std::string, Series> series;
  std::map<std::string, Series> failures;
  double y_max = -INFINITY, y_min = INFINITY;
  for (const auto& p : points) {
    const double y = p.metrics[metric];
    if (p.status == "ok" && std::isfinite(y)) {
      y_max = std::max(y_max, y);
      y_min = std::min(y_min, y);
    }
  }
  if (!std::isfinite(y_max)) y_max = 1.0, y_min = 0.0;
  const double top = y_max + 0.05 * std::max(y_max - y_min, 1e-12);
  for (const auto& p : points) {
    const double x = axis_value(p, axis), y = p.metrics[metric];
    if (p.status != "ok" || !std::isfinite(y)) {
      Series& s = failures[p.status];
      s.title = fmt::format("{}: {} point(s), drawn at the top", p.status == "ok" ? "no value" : p.status, 0);
      s.style = "points";
      s.point_type = 2;
      s.rows.push_back({x, top});
      continue;
    }
    const std::string g = group_of(p, with_others);
    Series& s = series[g];
    s.title = g;
    s.style = with_others ? "linespoints" : "points";
    s.rows.push_back({x, y});
  }
  const bool aggregate = !with_others && points.size() > kMaxScatter;
  for (auto& [g, s] : series) {
    std::sort(s.rows.begin(), s.rows.end());
    if (!aggregate) {
      f.series.push_back(s);
      continue;
    }
    Series mean{g + ": mean", "linespoints", {}, 7}, low{g + ": min", "lines", {}, 7}, high{g + ": max", "lines", {}, 7};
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
  std::map<std::string, std::size_t> failure_counts;
  for (const auto& p : points) {
    if (p.status != "ok" || !std::isfinite(p.metrics[metric])) ++failure_counts[p.status];
  }
  for (auto& [status, s] : failures) {
    s.title = fmt::format("{}: {} point(s), drawn at the top", status, failure_counts[status]);
    f.series.push_back(s);
  }
  const auto values = sweep.grid["axes"];
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& a : values) {
    if (a["key"] != axis) continue;
    for (const auto& v : a["values"]) lo = std::min(lo, v.get<double>()), hi = std::max(hi, v.get<double>());
  }
  f.log_x = lo > 0 && hi / lo > 50;
  // What this run shows: the extremes of the metric, where they occur.
  const PointRow* best = nullptr;
  const PointRow* worst = nullptr;
  for (const auto& p : points) {
    if (p.status != "ok" || !std::isfinite(p.metrics[metric])) continue;
    if (!best || p.metrics[metric] < best->metrics[metric]) best = &p;
    if (!worst || p.metrics[metric] > worst->metrics[metric]) worst = &p;
  }
  std::string extremes;
  if (best) {
    extremes = fmt::format(" Lowest {:.4g} ({}, {} = {:.4g}); highest {:.4g} ({}, {} = {:.4g}).", best->metrics[metric],
                           best->method, axis, axis_value(*best, axis), worst->metrics[metric], worst->method, axis,
                           axis_value(*worst, axis));
  }
  f.caption = fmt::format("{} {} against {}; {} ok, {} failed{}.{}", label.first,
                          aggregate ? "(mean and range over the other axes, per method)" : "of every stored point",
                          axis, sweep.ok, sweep.failed,
                          failures.empty() ? "" : " (failed points are the crosses at the top)", extremes);
  return f;
}

GnuplotFigure heat_map(const SweepInfo& sweep, const std::vector<PointRow>& points, const std::string& method,
                       const std::pair<std::string, std::string>& label, const std::string& x_axis,
                       const std::string& y_axis) {
  GnuplotFigure f;
  f.name = stem(sweep.name, label.first + "-map-" + method);
  f.title = fmt::format("{}: {} over ({}, {}), {}", sweep.name, label.first, x_axis, y_axis, method);
  f.xlabel = x_axis;
  f.ylabel = y_axis;
  f.zlabel = label.second;
  Series s;
  s.title = method;
  s.style = "image";
  Series failed;
  failed.style = "points";
  failed.point_type = 2;
  for (const auto& p : points) {
    if (p.method != method) continue;
    const double x = axis_value(p, x_axis), y = axis_value(p, y_axis);
    s.rows.push_back({x, y, p.status == "ok" ? p.metrics[0] : NAN});
    if (p.status != "ok") failed.rows.push_back({x, y});
  }
  std::sort(s.rows.begin(), s.rows.end());
  f.series.push_back(s);
  if (!failed.rows.empty()) {
    failed.title = fmt::format("failed: {} point(s)", failed.rows.size());
    f.series.push_back(failed);
  }
  f.caption = fmt::format("{} of {} over the ({}, {}) grid; failed points are blank and crossed.", label.first, method,
                          x_axis, y_axis);
  return f;
}

std::vector<GnuplotFigure> trace_figures(const storage::Database& db, const SweepInfo& sweep) {
  std::map<std::string, std::map<std::int64_t, Series>> by_signal;
  storage::Statement s = db.prepare("SELECT t.point_index, t.signal, t.t, t.value, p.params FROM traces AS t JOIN points AS p "
                                    "ON p.sweep_id = t.sweep_id AND p.point_index = t.point_index WHERE t.sweep_id = ? "
                                    "ORDER BY t.signal, t.point_index, t.sample");
  s.bind(1, sweep.id);
  std::vector<std::string> keys = {std::string(sweep.grid["method_parameter"])};
  for (const auto& a : sweep.grid["axes"]) keys.push_back(a["key"]);
  while (s.step()) {
    const std::int64_t point = s.column_int(0);
    auto& signal = by_signal[s.column_text(1)];
    if (!signal.count(point) && signal.size() >= kMaxSeries) continue;
    Series& series = signal[point];
    if (series.title.empty()) series.title = grid_label(nlohmann::json::parse(s.column_text(4)), keys);
    series.rows.push_back({s.column_double(2), s.is_null(3) ? NAN : s.column_double(3)});
  }
  std::vector<GnuplotFigure> figures;
  for (auto& [signal, series] : by_signal) {
    GnuplotFigure f;
    f.name = stem(sweep.name, "trace-" + signal);
    f.title = fmt::format("{}: {}(t)", sweep.name, signal);
    f.xlabel = "t (s)";
    f.ylabel = signal;
    // What this run shows: the largest |signal| and where it occurs.
    double peak = 0.0, peak_t = 0.0;
    std::string peak_of;
    for (const auto& [point, one] : series) {
      for (const auto& row : one.rows) {
        if (std::isfinite(row[1]) && std::abs(row[1]) > peak) peak = std::abs(row[1]), peak_t = row[0], peak_of = one.title;
      }
    }
    for (auto& [point, one] : series) f.series.push_back(std::move(one));
    f.caption = fmt::format("Stored time series of {} ({} point(s) shown); the largest |{}| is {:.4g} at t = {:.4g} s ({}).",
                            signal, f.series.size(), signal, peak, peak_t, peak_of);
    figures.push_back(std::move(f));
  }
  return figures;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> headline_metrics(const std::string& family) {
  if (family == "disturbance") return {{"attenuation_db", "attenuation (dB)"}, {"residual_amplitude", "residual amplitude"}};
  if (family == "transient") return {{"overshoot_pct", "overshoot (%)"}, {"settling_time", "settling time (s)"}};
  return {{"overshoot_pct", "theta1 overshoot (%)"}, {"peak_u", "peak |u|"}};
}

std::vector<GnuplotFigure> sweep_figures(const storage::Database& db, const SweepInfo& sweep) {
  const auto metrics = headline_metrics(sweep.family);
  std::vector<std::string> columns;
  for (const auto& m : metrics) columns.push_back(m.first);
  const std::vector<PointRow> points = load_points(db, sweep, columns);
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
  for (auto& f : trace_figures(db, sweep)) figures.push_back(std::move(f));
  return figures;
}

}  // namespace ctrlsweep::reports
