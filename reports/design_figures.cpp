#include "reports/design_figures.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/disturbance/cancellation_method.hpp"
#include "engine/disturbance/didf_design.hpp"
#include "engine/disturbance/scenarios.hpp"
#include "engine/common/input_error.hpp"
#include "engine/models/model_expression.hpp"
#include "engine/numerics/polynomial.hpp"
#include "engine/scenario/number_list.hpp"
#include "reports/figure_style.hpp"
#include "reports/report_data.hpp"
#include "reports/text_encoding.hpp"
#include "storage/schema.hpp"

namespace ctrlsweep::reports {
namespace {

using Complex = std::complex<double>;
constexpr std::size_t kMaxCurves = kMaxCurvesPerPanel;

std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return v;
}

// Rays of constant damping ratio and arcs of constant natural frequency (equal axes keep
// them round), drawn behind the data, over the view [-1.2, 0.2] x [-0.7, 0.7] reach widened
// to hold `holds` (the points that must be inside it), and that view's ranges.
std::vector<std::string> s_plane_grid(double reach, const std::vector<Complex>& holds = {}) {
  std::vector<std::string> extra;
  double x_lo = -1.2 * reach, x_hi = 0.2 * reach, y_half = 0.7 * reach;
  for (const Complex& p : holds) {
    x_lo = std::min(x_lo, p.real() - 0.05 * reach);
    x_hi = std::max(x_hi, p.real() + 0.05 * reach);
    y_half = std::max(y_half, std::abs(p.imag()) + 0.05 * reach);
  }
  for (const double zeta : {0.2, 0.4, 0.6, 0.8}) {
    // To the edge of the view: arrows are not clipped.
    const double s_zeta = std::sqrt(1.0 - zeta * zeta), length = reach * std::min(1.2 / zeta, 0.7 / s_zeta);
    const double x = -zeta * length, y = s_zeta * length;
    for (const double side : {1.0, -1.0}) {
      extra.push_back(fmt::format("set arrow from 0,0 to {:.10g},{:.10g} nohead back lc rgb '#bbbbbb' dt 3", x, side * y));
    }
    extra.push_back(fmt::format("set label {} at {:.10g},{:.10g} font ',8' tc rgb '#888888' back",
                                gnuplot_enhanced_string(fmt::format("zeta={:.1f}", zeta)), -0.6 * zeta * reach,
                                0.6 * s_zeta * reach));
  }
  const double step = std::pow(10.0, std::floor(std::log10(reach)));
  for (double wn = step; wn <= reach * 1.0001; wn += step) {
    extra.push_back(fmt::format(
        // fc as well as the border's lc: with `fs empty` alone the SVG terminal strokes the
        // arc in the background colour (white on white).
        "set object circle at 0,0 size {:.10g} arc [90:270] fc rgb '#bbbbbb' fs empty border lc rgb '#bbbbbb' dt 3 back",
        wn));
  }
  extra.push_back(fmt::format("set xrange [{:.10g}:{:.10g}]", x_lo, x_hi));
  extra.push_back(fmt::format("set yrange [{:.10g}:{:.10g}]", -y_half, y_half));
  return extra;
}

// One panel of a stacked figure (Bode, coefficient diagram).
GnuplotFigure panel_of(std::string title, std::string xlabel, std::string ylabel, bool log_x, bool log_y) {
  GnuplotFigure panel;
  panel.title = std::move(title);
  panel.xlabel = std::move(xlabel);
  panel.ylabel = std::move(ylabel);
  panel.log_x = log_x;
  panel.log_y = log_y;
  return panel;
}

// Panels one above another on a shared horizontal axis, under one legend.
GnuplotFigure stacked_figure(std::string name, std::string title, std::vector<GnuplotFigure> panels,
                             std::vector<LegendEntry> legend) {
  GnuplotFigure figure;
  figure.name = std::move(name);
  figure.title = std::move(title);
  figure.panels = std::move(panels);
  figure.panel_columns = 1;
  figure.legend = std::move(legend);
  return figure;
}

// Root locus in l and the Nyquist plot of G_n with -1/N(l), for a DIDF sweep whose l is an
// axis at fixed (manual) kp, kq: the paper's Example 2 study.
std::vector<GnuplotFigure> didf_locus(const storage::Database& db, const SweepInfo& sweep, const SeriesFilter& filter) {
  std::vector<GnuplotFigure> figures;
  bool has_l = false;
  double l_lo = INFINITY, l_hi = -INFINITY;
  for (const auto& a : sweep.grid["axes"]) {
    if (a["key"] != "l") continue;
    has_l = true;
    for (const auto& v : a["values"]) {
      if (!filter.keeps({{"l", v}})) continue;  // the reader's --show l=...
      l_lo = std::min(l_lo, v.get<double>()), l_hi = std::max(l_hi, v.get<double>());
    }
  }
  if (!has_l || !(l_lo < l_hi)) return figures;
  storage::Statement s = db.prepare(
      "SELECT d.kp, d.kq, d.w0, d.injection, d.shifter, d.plant, d.controller, p.parameters FROM v_disturbance AS d "
      "JOIN v_points AS p ON p.sweep = d.sweep AND p.point_index = d.point_index WHERE d.sweep = ? AND d.method IN "
      "('didf', 'didf_averaged') AND d.kp IS NOT NULL LIMIT 1");
  s.bind(1, sweep.name);
  if (!s.step()) return figures;
  const double kp = s.column_double(0), kq = s.column_double(1), w0 = s.column_double(2);
  const auto injection = disturbance::parse_injection(s.column_text(3));
  const auto shifter = disturbance::parse_phase_shifter(s.column_text(4));
  // The point's own loop: its plant and controller texts evaluated with its parameters
  // (the file's texts are untrusted: a text that does not evaluate gives no figure).
  std::optional<disturbance::FeedbackLoop> evaluated;
  try {
    const nlohmann::json parameters = parse_stored_json(s.column_text(7), "the DIDF l study's parameters");
    const auto value = [&](std::string_view name) {
      const auto it = parameters.find(std::string(name));
      if (it == parameters.end() || !it->is_number()) throw InputError(fmt::format("no value for '{}'", name));
      return it->get<double>();
    };
    if (s.is_null(5)) {  // stored before the loop's texts were (a preset, by name)
      const auto kc = parameters.find("kc");
      evaluated.emplace(disturbance::scenario_loop(sweep.scenario, kc != parameters.end() && kc->is_number() ? kc->get<double>() : 5.0));
    } else {
      evaluated.emplace(ModelExpression::parse(s.column_text(5), "plant").transfer_function(value),
                        ModelExpression::parse(s.column_text(6), "controller").transfer_function(value));
    }
  } catch (const std::exception&) {
    return figures;
  }
  const disturbance::FeedbackLoop& loop = *evaluated;
  const std::vector<double> grid = logspace(l_lo, l_hi, 200);
  const disturbance::RootLocusResult locus = disturbance::didf_root_locus(loop, kp, kq, w0, injection, shifter, grid);

  GnuplotFigure f;
  f.name = figure_stem(sweep.name, "root-locus-l");
  f.title = fmt::format("Root locus in l (kp = {:.5g}, kq = {:.5g}, {})", kp, kq, s.column_text(3));
  f.xlabel = "Re s (1/s)";
  f.ylabel = "Im s (rad/s)";
  Series ideal{"ideal j (complex coefficients)", "points", {}, 7, 0}, real{"real phase shifter", "points", {}, 6, 1};
  for (const auto& p : locus.points) {
    for (const auto& r : p.ideal_roots) ideal.rows.push_back({r.real(), r.imag()});
    for (const auto& r : p.real_roots) real.rows.push_back({r.real(), r.imag()});
  }
  // The loci nearly coincide: the real shifter's (larger, open) circles first, the ideal
  // dots drawn over them, so both stay visible.
  f.series = {real, ideal};
  f.equal_axes = true;
  f.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1"};
  // Where the locus starts and ends in l (its direction), and where it crosses into the
  // right half-plane (a root on the imaginary axis at the crossing frequency).
  if (!locus.points.empty()) {
    // The branch that crosses first is the upper one: its ends, marked with their l.
    for (const auto* p : {&locus.points.front(), &locus.points.back()}) {
      if (p->ideal_roots.empty()) continue;
      const Complex top = *std::max_element(p->ideal_roots.begin(), p->ideal_roots.end(),
                                            [](const Complex& a, const Complex& b) { return a.imag() < b.imag(); });
      f.extra.push_back(fmt::format("set label {} at {:.10g},{:.10g} offset char 0.5,0.5 font ',9' tc rgb '#0072B2'",
                                    gnuplot_enhanced_string(fmt::format("l={:.3g}", p->l)), top.real(), top.imag()));
    }
  }
  double bound = 0.0;
  for (const auto& p : locus.points) {
    for (const auto& r : p.ideal_roots) bound = std::max({bound, std::abs(r.real()), std::abs(r.imag())});
    for (const auto& r : p.real_roots) bound = std::max({bound, std::abs(r.real()), std::abs(r.imag())});
  }
  if (bound > 0.0) {  // square ranges: with equal axes the plot then fills its width
    f.extra.push_back(fmt::format("set xrange [{:.10g}:{:.10g}]", -1.05 * bound, 1.05 * bound));
    f.extra.push_back(fmt::format("set yrange [{:.10g}:{:.10g}]", -1.05 * bound, 1.05 * bound));
  }
  // The direction of increasing l: at a quarter, half and three quarters of the l grid,
  // an arrow from each ideal root towards the nearest root of the next l, of a fixed
  // length (the roots move by very different amounts).
  if (bound > 0.0 && locus.points.size() > 4) {
    for (const double at : {0.25, 0.5, 0.75}) {
      const auto i = static_cast<std::size_t>(at * static_cast<double>(locus.points.size() - 2));
      const auto& here = locus.points[i].ideal_roots;
      const auto& next = locus.points[i + 1].ideal_roots;
      for (const Complex& r : here) {
        if (next.empty()) break;
        const Complex to = *std::min_element(next.begin(), next.end(),
                                             [&](const Complex& a, const Complex& b) { return std::abs(a - r) < std::abs(b - r); });
        const Complex step = to - r;
        if (!(std::abs(step) > 1e-12 * bound)) continue;
        const Complex head = r + step / std::abs(step) * (0.1 * bound);
        f.extra.push_back(fmt::format("set arrow from {:.10g},{:.10g} to {:.10g},{:.10g} head filled size screen "
                                      "0.018,25 lc rgb '#000000' lw 1.5 front",
                                      r.real(), r.imag(), head.real(), head.imag()));
      }
    }
  }
  for (const auto* c : {&locus.ideal_crossing, &locus.real_crossing}) {
    if (!*c) continue;
    const bool ideal_one = c == &locus.ideal_crossing;
    f.extra.push_back(fmt::format(
        "set label {} at 0,{:.10g} point pt 6 ps 1.5 lc rgb '#D55E00' offset char 1,{} font ',9' tc rgb '#D55E00'",
        gnuplot_enhanced_string(fmt::format("{} crossing: l = {:.4g}", ideal_one ? "ideal" : "real", (*c)->l)),
        (*c)->frequency,
        ideal_one ? "1" : "-1"));
  }
  const auto crossing = [](const std::optional<disturbance::StabilityCrossing>& c) {
    return c ? fmt::format("l = {:.4g} at {:.4g} rad/s", c->l, c->frequency) : std::string("none in the range");
  };
  f.caption = fmt::format(
      "Roots of the loop with N_d(l) = (kp + j kq) l^2 for l in [{:.3g}, {:.3g}], arrows in the direction of "
      "increasing l, the crossings of the imaginary axis marked. Crossing into the right half-plane: "
      "ideal j {}; real shifter {}.",
      l_lo, l_hi, crossing(locus.ideal_crossing), crossing(locus.real_crossing));
  figures.push_back(f);

  GnuplotFigure n;
  n.name = figure_stem(sweep.name, "nyquist");
  n.title = "Nyquist plot of G_n = K G and -1/N(l)";
  n.xlabel = "Re";
  n.ylabel = "Im";
  const TransferFunction open = loop.open_loop();
  Series curve{"G_n(jw), w > 0", "lines", {}, 7, -1};
  for (double w : logspace(0.01 * w0, 100.0 * w0, 600)) {
    const Complex g = open(Complex(0.0, w));
    if (std::abs(g) < 1e3) curve.rows.push_back({g.real(), g.imag()});
  }
  const double sign = injection == disturbance::Injection::kAdd ? 1.0 : -1.0;
  Series minus{"-1/N(l), N = 1 +- N_d(l)", "points", {}, 7, -1};
  std::vector<std::pair<double, Complex>> along;  // (l, -1/N(l))
  for (double l : logspace(l_lo, l_hi, 60)) {
    const Complex nl = 1.0 + sign * Complex(kp, kq) * l * l;
    const Complex m = -1.0 / nl;
    if (std::abs(m) >= 1e3) continue;
    minus.rows.push_back({m.real(), m.imag()});
    along.emplace_back(l, m);
  }
  const Complex at_w0 = open(Complex(0.0, w0));
  Series design{fmt::format("G_n(j w0), w0 = {:.4g}", w0), "points", {{at_w0.real(), at_w0.imag()}}, 5, -1};
  n.series = {curve, minus, design};
  n.equal_axes = true;
  n.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1"};
  // The region the condition lives in: -1/N(l), G_n(j w0) and -1, with equal axes; the
  // rest of G_n's curve (towards -j infinity for an integrating loop) runs off it.
  double x_lo = std::min(-1.0, at_w0.real()), x_hi = std::max(-1.0, at_w0.real());
  double y_lo = std::min(0.0, at_w0.imag()), y_hi = std::max(0.0, at_w0.imag());
  for (const auto& [l, m] : along) {
    x_lo = std::min(x_lo, m.real()), x_hi = std::max(x_hi, m.real());
    y_lo = std::min(y_lo, m.imag()), y_hi = std::max(y_hi, m.imag());
  }
  const double extent = 0.75 * std::max({x_hi - x_lo, y_hi - y_lo, 0.5});
  const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
  n.extra.push_back(fmt::format("set xrange [{:.10g}:{:.10g}]", cx - extent, cx + extent));
  n.extra.push_back(fmt::format("set yrange [{:.10g}:{:.10g}]", cy - extent, cy + extent));
  n.extra.push_back("set object circle at -1,0 size char 0.4 fs solid fc rgb '#000000' front");
  n.clipped = "the view holds -1/N(l), G_n(j w0) and -1; the rest of G_n's curve runs off it";
  // Labelled in l at five points (the ends and three between, evenly in log l), above
  // the locus, and inside the frame: right-aligned in its right quarter.
  Complex placed(INFINITY, INFINITY);
  for (std::size_t k = 0; k < 5 && !along.empty(); ++k) {
    const std::size_t i = k * (along.size() - 1) / 4;
    const auto& [l, m] = along[i];
    if (std::abs(m - placed) < 0.25 * extent) continue;  // a label's width: they would overlap
    placed = m;
    const bool left = m.real() > cx + 0.5 * extent, right = m.real() < cx - 0.6 * extent;
    n.extra.push_back(fmt::format("set label {} at {:.10g},{:.10g} {} offset char 0,0.9 font ',9' tc rgb '#D55E00'",
                                  gnuplot_enhanced_string(fmt::format("l={:.3g}", l)), m.real(), m.imag(),
                                  left ? "right" : right ? "left" : "center"));
  }
  // Where G_n(jw) meets -1/N(l): there sign (kp + j kq) l^2 = -1/G_n - 1 is real and
  // positive. Its imaginary part changes sign between two samples of w; bisection there.
  const Complex gain(kp, kq);
  const auto l_squared = [&](double w) { return (-1.0 / open(Complex(0.0, w)) - 1.0) / (sign * gain); };
  std::vector<std::pair<double, double>> meets;  // (w, l)
  const std::vector<double> ws = logspace(0.01 * w0, 100.0 * w0, 2000);
  for (std::size_t i = 0; i + 1 < ws.size(); ++i) {
    double a = ws[i], b = ws[i + 1];
    double fa = l_squared(a).imag();
    if (!std::isfinite(fa) || !std::isfinite(l_squared(b).imag()) || (fa > 0.0) == (l_squared(b).imag() > 0.0)) continue;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (a + b), fm = l_squared(mid).imag();
      if ((fm > 0.0) == (fa > 0.0)) a = mid, fa = fm;
      else b = mid;
    }
    const Complex l2 = l_squared(0.5 * (a + b));
    if (l2.real() > 0.0 && std::abs(l2.imag()) <= 1e-6 * std::abs(l2)) meets.emplace_back(0.5 * (a + b), std::sqrt(l2.real()));
  }
  for (const auto& [w, l] : meets) {
    const Complex g = open(Complex(0.0, w));
    const bool left = g.real() > cx + 0.2 * extent, right = g.real() < cx - 0.2 * extent;
    n.extra.push_back(fmt::format("set label {} at {:.10g},{:.10g} point pt 6 ps 2 lc rgb '#000000' {} offset char 0,-1.6 "
                                  "font ',9' front",
                                  gnuplot_enhanced_string(fmt::format("G_n = -1/N: w = {:.4g} rad/s, l = {:.3g}", w, l)),
                                  g.real(), g.imag(), left ? "right" : right ? "left" : "center"));
  }
  std::string meeting = "G_n(jw) does not meet -1/N(l) for any l > 0 over w in [0.01 w0, 100 w0]";
  if (!meets.empty()) {
    meeting = "G_n(jw) meets -1/N(l) (circled)";
    for (const auto& [w, l] : meets) meeting += fmt::format(" at w = {:.4g} rad/s, l = {:.4g};", w, l);
    meeting.pop_back();
  }
  n.caption = fmt::format(
      "The describing-function oscillation condition is G_n(jw) = -1/N(l); the design puts -1/N at G_n(j w0) = "
      "{:.4g} {:+.4g}j. {}. The view holds -1/N(l), G_n(j w0) and -1 (the dot); the rest of G_n's curve runs off it.",
      at_w0.real(), at_w0.imag(), meeting);
  figures.push_back(n);
  return figures;
}

// Pole map, Bode magnitude and phase, and coefficient diagram of one family of stored
// polynomials (label, polynomial; at most kMaxCurves, evenly spread over it). `suffix`
// names the family's figures apart ("-base_butterworth6"), `family` titles them.
std::vector<GnuplotFigure> polynomial_family_figures(const SweepInfo& sweep,
                                                     const std::vector<std::pair<std::string, std::string>>& all,
                                                     const std::string& suffix, const std::string& family) {
  // Labels of two parts, "cra n=5": the design (first word) by marker and dash, the rest
  // by colour (apply_factored_style), which reads with twice the curves.
  const auto split = [](const std::string& label) {
    const std::size_t space = label.find(' ');
    return space == std::string::npos ? std::pair<std::string, std::string>{label, ""}
                                      : std::pair<std::string, std::string>{label.substr(0, space), label.substr(space + 1)};
  };
  std::set<std::string> firsts;
  bool two_parts = true;
  for (const auto& [label, text] : all) {
    firsts.insert(split(label).first);
    two_parts = two_parts && !split(label).second.empty();
  }
  const bool factored = two_parts && firsts.size() >= 2 && firsts.size() <= kDashCount;
  std::vector<std::pair<std::string, Polynomial>> polys;
  const std::size_t n = all.size(), shown_count = std::min(n, kMaxCurves);
  for (std::size_t i = 0; i < shown_count; ++i) {
    const std::size_t at = shown_count == 1 ? 0 : i * (n - 1) / (shown_count - 1);
    polys.emplace_back(all[at].first, Polynomial::from_highest_first(parse_number_list(all[at].second, "polynomial")));
  }
  // Words every label shares ("scaled butterworth6 n=6" in one base's family) say nothing
  // the title does not: the legend keeps what differs ("k=1.5").
  if (polys.size() > 1) {
    const auto words = [](const std::string& label) {
      std::vector<std::string> w;
      for (std::size_t start = 0; start < label.size();) {
        const std::size_t end = std::min(label.find(' ', start), label.size());
        if (end > start) w.push_back(label.substr(start, end - start));
        start = end + 1;
      }
      return w;
    };
    std::vector<std::string> common = words(polys.front().first);
    for (const auto& [label, p] : polys) {
      const std::vector<std::string> w = words(label);
      std::erase_if(common, [&](const std::string& c) { return std::find(w.begin(), w.end(), c) == w.end(); });
    }
    for (auto& [label, p] : polys) {
      std::string kept;
      for (const std::string& w : words(label)) {
        if (std::find(common.begin(), common.end(), w) == common.end()) kept += (kept.empty() ? "" : " ") + w;
      }
      if (!kept.empty()) label = kept;
    }
  }
  std::vector<GnuplotFigure> figures;
  if (polys.empty()) return figures;
  const std::string shown = fmt::format("{} of {} distinct stable polynomial(s){}", polys.size(), n,
                                        family.empty() ? " of the sweep" : " of this base");
  // One style per polynomial, the same in every figure of the set: styled once on the
  // pole map, copied to the others.
  GnuplotFigure poles;
  poles.name = figure_stem(sweep.name, "pole-map" + suffix);
  poles.title = "Closed-loop poles" + family;
  poles.xlabel = "Re s (1/s)";
  poles.ylabel = "Im s (rad/s)";
  poles.equal_axes = true;
  std::vector<std::vector<Complex>> roots;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    roots.push_back(polys[i].second.roots());
    Series pole{polys[i].first, "points", {}, series_point_type(i), -1};
    for (const auto& r : roots.back()) pole.rows.push_back({r.real(), r.imag()});
    poles.series.push_back(pole);
  }
  if (factored) {
    std::vector<std::pair<std::string, std::string>> factors;
    for (const auto& [label, p] : polys) factors.push_back(split(label));
    (void)apply_factored_style(poles, factors, false);
  }
  // Each series' look, for the other figures and for a legend of the set's own.
  std::vector<LegendEntry> looks;
  for (std::size_t i = 0; i < poles.series.size(); ++i) {
    const Series& s = poles.series[i];
    const auto k = static_cast<std::size_t>(s.style_index >= 0 ? s.style_index : static_cast<int>(i));
    looks.push_back({s.title, s.colour.empty() ? series_colour(k) : s.colour, series_dash(k), s.point_type});
    poles.series[i].style_index = static_cast<int>(k);
  }
  const auto styled = [&](std::size_t i, std::string style, std::vector<std::vector<double>> rows) {
    Series s{polys[i].first, std::move(style), std::move(rows), poles.series[i].point_type, poles.series[i].style_index};
    s.colour = poles.series[i].colour;
    return s;
  };
  // The set's legend: the factored one, or one entry a polynomial.
  std::vector<LegendEntry> legend = poles.legend;
  if (legend.empty()) legend = looks;

  // Pole map: every pole inside the view; where a few lie far out (beyond 1.2 times the
  // reach of 90 % of them), a second panel zooms on the dominant ones.
  std::vector<double> magnitudes;
  for (const auto& rs : roots) {
    for (const auto& r : rs) magnitudes.push_back(std::abs(r));
  }
  std::sort(magnitudes.begin(), magnitudes.end());
  std::vector<Complex> every_pole;
  for (const auto& rs : roots) every_pole.insert(every_pole.end(), rs.begin(), rs.end());
  const double reach_all = 1.05 * magnitudes.back();
  const double reach =
      1.05 * magnitudes[static_cast<std::size_t>(0.9 * static_cast<double>(magnitudes.size() - 1))];
  const auto beyond = static_cast<std::size_t>(
      std::count_if(magnitudes.begin(), magnitudes.end(), [&](double m) { return m > 1.2 * reach; }));
  poles.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1 lw 1.5"};
  if (beyond > 0 && reach > 0.0) {
    GnuplotFigure whole = poles, dominant = poles;
    whole.title = "every pole";
    whole.legend.clear();
    dominant.title = fmt::format("dominant poles, |s| < {:.3g} rad/s", 1.2 * reach);
    dominant.legend.clear();
    for (const std::string& e : s_plane_grid(reach_all, every_pole)) whole.extra.push_back(e);
    for (const std::string& e : s_plane_grid(reach)) dominant.extra.push_back(e);
    dominant.clipped = "a zoom on the dominant poles; the panel beside it shows every pole";
    poles.panels = {whole, dominant};
    poles.series.clear();
    poles.legend = legend;
    poles.extra.clear();
  } else if (reach_all > 0.0) {
    for (const std::string& e : s_plane_grid(reach_all, every_pole)) poles.extra.push_back(e);
  }
  poles.caption = "Roots of the stored closed-loop polynomials (" + shown + "), equal axes, with rays of constant "
                  "damping ratio zeta and arcs of constant natural frequency w_n" +
                  (beyond > 0 ? fmt::format("; every pole on the left, and on the right the view of the dominant "
                                            "ones ({} pole(s) lie beyond |s| = {:.3g})",
                                            beyond, 1.2 * reach)
                              : std::string()) + ".";

  // Bode diagram: magnitude over phase on one frequency axis, over the system's own
  // decades (a decade below the slowest pole to one above the fastest), ending a decade
  // beyond where the last curve falls below -60 dB (the plot shows down to -80 dB).
  double w_hi = 0.0, w_lo = INFINITY;
  for (const auto& rs : roots) {
    for (const auto& r : rs) w_hi = std::max(w_hi, std::abs(r)), w_lo = std::min(w_lo, std::abs(r));
  }
  GnuplotFigure magnitude = panel_of("magnitude", "", "|G(jw)| (dB)", true, false);
  GnuplotFigure phase = panel_of("phase", "w (rad/s)", "arg G(jw) (deg)", true, false);
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const Polynomial& p = polys[i].second;
    std::vector<std::vector<double>> mag_rows, arg_rows;
    const double a0 = p.coefficient(0);
    double previous = NAN;
    for (double w : logspace(0.1 * std::max(w_lo, 1e-6), 10.0 * std::max(w_hi, 1e-6), 400)) {
      const Complex g = a0 / p.evaluate(Complex(0.0, w));
      mag_rows.push_back({w, 20.0 * std::log10(std::abs(g))});
      // Continuous phase: whole turns added where the principal value jumps.
      double a = std::arg(g) * 180.0 / std::numbers::pi;
      if (!std::isnan(previous)) {
        while (a - previous > 180.0) a -= 360.0;
        while (a - previous < -180.0) a += 360.0;
      }
      previous = a;
      arg_rows.push_back({w, a});
    }
    magnitude.series.push_back(styled(i, "lines", std::move(mag_rows)));
    phase.series.push_back(styled(i, "lines", std::move(arg_rows)));
  }
  double w_end = 0.0;
  bool every_curve_falls = true;
  for (const Series& m : magnitude.series) {
    const auto below = std::find_if(m.rows.begin(), m.rows.end(), [](const auto& r) { return r[1] < -60.0; });
    if (below == m.rows.end()) {
      every_curve_falls = false;
      break;
    }
    w_end = std::max(w_end, (*below)[0]);
  }
  if (every_curve_falls && w_end > 0.0) {
    w_end *= 10.0;
    for (GnuplotFigure* figure : {&magnitude, &phase}) {
      for (Series& curve : figure->series) std::erase_if(curve.rows, [&](const auto& r) { return r[0] > w_end; });
    }
  }
  // xfix: the axis ends at the data, not at the next decade's tic; the magnitude panel
  // shares the phase panel's frequency axis and leaves its tic labels to it.
  magnitude.extra = {"set yrange [-80:*]", "set autoscale xfix", "set format x ''"};
  magnitude.clipped = "the magnitude axis ends at -80 dB";
  phase.extra = {"set ytics 90", "set autoscale xfix"};
  GnuplotFigure bode = stacked_figure(figure_stem(sweep.name, "frequency-response" + suffix),
                                      "Bode diagram of G = a_0/P(s)" + family, {magnitude, phase}, legend);
  bode.caption = "Magnitude (down to -80 dB) and unwrapped phase of G = a_0/P(jw) (" + shown + ") on one frequency "
                 "axis; a monotone magnitude has no resonant peak, and an n-th order all-pole G ends at -90 n degrees.";

  // Coefficient diagram in Manabe's convention: the coefficients a_i on a log axis against
  // i decreasing to the right, and below them the stability indices
  // gamma_i = a_i^2 / (a_(i+1) a_(i-1)) with CDM's standard gamma = 2 as the reference; the
  // legend names each polynomial's equivalent time constant tau = a_1/a_0.
  int top_degree = 0;
  for (const auto& [label, p] : polys) top_degree = std::max(top_degree, p.degree());
  GnuplotFigure coefficients = panel_of("coefficients a_i", "", "a_i", false, true);
  GnuplotFigure indices = panel_of("stability indices gamma_i", "i (power of s)", "gamma_i", false, true);
  const std::string x_range = fmt::format("set xrange [{}:{}]", top_degree + 0.5, -0.5);  // i decreasing
  coefficients.extra = {x_range, "set xtics 1", "set format x ''"};
  indices.extra = {x_range, "set xtics 1", "set arrow from graph 0, first 2 to graph 1, first 2 nohead back lc rgb '#555555' dt 2",
                   "set label 'CDM standard: 2' at graph 0.02, first 2 offset 0,0.6 font ',9' tc rgb '#555555'"};
  std::vector<LegendEntry> cdm_legend = legend;
  const bool every_tau = legend.size() == polys.size();
  std::string taus;
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const Polynomial& p = polys[i].second;
    std::vector<std::vector<double>> a_rows, gamma_rows;
    for (int k = 0; k <= p.degree(); ++k) a_rows.push_back({static_cast<double>(k), std::abs(p.coefficient(k))});
    for (int k = 1; k < p.degree(); ++k) {
      const double g = p.coefficient(k) * p.coefficient(k) / (p.coefficient(k + 1) * p.coefficient(k - 1));
      if (std::isfinite(g) && g > 0.0) gamma_rows.push_back({static_cast<double>(k), g});
    }
    coefficients.series.push_back(styled(i, "linespoints", std::move(a_rows)));
    indices.series.push_back(styled(i, "linespoints", std::move(gamma_rows)));
    const double tau = p.coefficient(1) / p.coefficient(0);
    taus += fmt::format("{}{}: {:.4g} s", i ? "; " : "", polys[i].first, tau);
    if (every_tau && std::isfinite(tau)) cdm_legend[i].title = fmt::format("{}, tau={:.3g} s", legend[i].title, tau);
    if (every_tau) cdm_legend[i].point_type = poles.series[i].point_type;
  }
  GnuplotFigure cdm = stacked_figure(figure_stem(sweep.name, "coefficient-diagram" + suffix),
                                     "Coefficient diagram (Manabe)" + family, {coefficients, indices}, cdm_legend);
  cdm.caption = "Coefficient diagram in Manabe's convention (" + shown + "): a_i on a log axis against i decreasing to "
                "the right, and the stability indices gamma_i = a_i^2/(a_(i+1) a_(i-1)) below, with CDM's standard "
                "gamma_i = 2; the curvature of the a_i line is set by the gamma_i (or the characteristic ratios). "
                "Equivalent time constants tau = a_1/a_0: " + taus + ".";
  figures = {poles, bode, cdm};
  return figures;
}

// The polynomial figures of a sweep: one set per base polynomial when a transient sweep
// scales several (the CRA paper's examples are unrelated polynomials whose poles lie
// decades apart; drawn together, one flattens the others), else one set.
std::vector<GnuplotFigure> polynomial_figures(const storage::Database& db, const SweepInfo& sweep,
                                               const SeriesFilter& filter) {
  const std::string label_sql =
      sweep.family == "pendubot"
          ? "linearization || ' ' || design"
          // What tells the polynomials apart: the base only when there is one, k only when scaled.
          : "design || CASE WHEN base <> 'none' THEN ' ' || base ELSE '' END || ' n=' || \"order\" || "
            "CASE WHEN abs(k - 1) > 1e-12 OR design = 'scaled' THEN ' k=' || round(k, 3) ELSE '' END";
  const std::string base_sql = sweep.family == "transient" ? "base" : "'none'";
  storage::Statement s = db.prepare(fmt::format(
      "SELECT {}, polynomial, {}, params FROM {} AS r WHERE {} AND polynomial IS NOT NULL AND status = 'ok' "
      "ORDER BY r.row_id",
      label_sql, base_sql, storage::results_table(parse_family(sweep.family)), storage::sweep_rows(sweep.id, "r")));
  // Each distinct polynomial once, at its first point the filter keeps.
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> by_base;
  std::vector<std::pair<std::string, std::string>> all;
  std::set<std::string> seen;
  while (s.step()) {
    if (!filter.empty() && !filter.keeps(parse_stored_json(s.column_text(3), fmt::format("{}: sweep '{}': a point's "
                                                                                         "parameters",
                                                                                         db.path(), sweep.name)))) {
      continue;
    }
    if (!seen.insert(s.column_text(1)).second) continue;
    all.emplace_back(s.column_text(0), s.column_text(1));
    by_base[s.column_text(2)].push_back(all.back());
  }
  std::vector<GnuplotFigure> figures;
  if (all.empty()) return figures;
  constexpr std::size_t kMaxBaseFamilies = 8;
  if (by_base.size() < 2 || by_base.size() > kMaxBaseFamilies || by_base.count("none")) {
    return polynomial_family_figures(sweep, all, "", "");
  }
  for (const auto& [base, members] : by_base) {
    for (auto& f : polynomial_family_figures(sweep, members, "-base_" + file_stem(base), " (base " + base + ")")) {
      figures.push_back(std::move(f));
    }
  }
  return figures;
}

}  // namespace

std::vector<GnuplotFigure> design_figures(const storage::Database& db, const SweepInfo& sweep,
                                          const SeriesFilter& filter) {
  if (sweep.family == "disturbance") return didf_locus(db, sweep, filter);
  return polynomial_figures(db, sweep, filter);
}

}  // namespace ctrlsweep::reports
