#include "reports/design_figures.hpp"

#include <cmath>
#include <complex>
#include <map>

#include <fmt/format.h>

#include "engine/disturbance/cancellation_method.hpp"
#include "engine/disturbance/didf_design.hpp"
#include "engine/disturbance/scenarios.hpp"
#include "engine/number_list.hpp"
#include "engine/polynomial.hpp"

namespace ctrlsweep::reports {
namespace {

using Complex = std::complex<double>;
constexpr std::size_t kMaxCurves = 12;

std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
  return v;
}

// Root locus in l and the Nyquist plot of G_n with -1/N(l), for a DIDF sweep whose l is an
// axis at fixed (manual) kp, kq: the paper's Example 2 study.
std::vector<GnuplotFigure> didf_locus(const storage::Database& db, const SweepInfo& sweep) {
  std::vector<GnuplotFigure> figures;
  bool has_l = false;
  double l_lo = INFINITY, l_hi = -INFINITY;
  for (const auto& a : sweep.grid["axes"]) {
    if (a["key"] != "l") continue;
    has_l = true;
    for (const auto& v : a["values"]) l_lo = std::min(l_lo, v.get<double>()), l_hi = std::max(l_hi, v.get<double>());
  }
  if (!has_l) return figures;
  storage::Statement s = db.prepare(
      "SELECT kp, kq, w0, injection, shifter, kc FROM v_disturbance WHERE sweep = ? AND method IN ('didf', "
      "'didf_averaged') AND kp IS NOT NULL LIMIT 1");
  s.bind(1, sweep.name);
  if (!s.step()) return figures;
  const double kp = s.column_double(0), kq = s.column_double(1), w0 = s.column_double(2);
  const auto injection = disturbance::parse_injection(s.column_text(3));
  const auto shifter = disturbance::parse_phase_shifter(s.column_text(4));
  const double kc = s.is_null(5) ? 5.0 : s.column_double(5);
  const disturbance::FeedbackLoop loop = disturbance::scenario_loop(sweep.scenario, kc);
  const std::vector<double> grid = logspace(l_lo, l_hi, 200);
  const disturbance::RootLocusResult locus = disturbance::didf_root_locus(loop, kp, kq, w0, injection, shifter, grid);

  GnuplotFigure f;
  f.name = figure_stem(sweep.name, "root-locus-l");
  f.title = fmt::format("{}: root locus in l (kp = {:.5g}, kq = {:.5g}, {})", sweep.name, kp, kq, s.column_text(3));
  f.xlabel = "Re s";
  f.ylabel = "Im s";
  Series ideal{"ideal j (complex coefficients)", "points", {}, 7}, real{"real phase shifter", "points", {}, 6};
  for (const auto& p : locus.points) {
    for (const auto& r : p.ideal_roots) ideal.rows.push_back({r.real(), r.imag()});
    for (const auto& r : p.real_roots) real.rows.push_back({r.real(), r.imag()});
  }
  f.series = {ideal, real};
  f.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1"};
  const auto crossing = [](const std::optional<disturbance::StabilityCrossing>& c) {
    return c ? fmt::format("l = {:.4g} at {:.4g} rad/s", c->l, c->frequency) : std::string("none in the range");
  };
  f.caption = fmt::format(
      "Roots of the loop with N_d(l) = (kp + j kq) l^2 for l in [{:.3g}, {:.3g}]. Crossing into the right half-plane: "
      "ideal j {}; real shifter {}.",
      l_lo, l_hi, crossing(locus.ideal_crossing), crossing(locus.real_crossing));
  figures.push_back(f);

  GnuplotFigure n;
  n.name = figure_stem(sweep.name, "nyquist");
  n.title = fmt::format("{}: Nyquist plot of G_n = K G and -1/N(l)", sweep.name);
  n.xlabel = "Re";
  n.ylabel = "Im";
  const TransferFunction open = loop.open_loop();
  Series curve{"G_n(jw), w > 0", "lines", {}, 7};
  for (double w : logspace(0.01 * w0, 100.0 * w0, 600)) {
    const Complex g = open(Complex(0.0, w));
    if (std::abs(g) < 1e3) curve.rows.push_back({g.real(), g.imag()});
  }
  const double sign = injection == disturbance::Injection::kAdd ? 1.0 : -1.0;
  Series minus{"-1/N(l), N = 1 +- N_d(l)", "points", {}, 7};
  for (double l : logspace(l_lo, l_hi, 60)) {
    const Complex nl = 1.0 + sign * Complex(kp, kq) * l * l;
    const Complex m = -1.0 / nl;
    if (std::abs(m) < 1e3) minus.rows.push_back({m.real(), m.imag()});
  }
  const Complex at_w0 = open(Complex(0.0, w0));
  Series design{fmt::format("G_n(j w0), w0 = {:.4g}", w0), "points", {{at_w0.real(), at_w0.imag()}}, 5};
  n.series = {curve, minus, design};
  n.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1"};
  n.caption = fmt::format(
      "The describing-function oscillation condition is G_n(jw) = -1/N(l); the design puts -1/N at G_n(j w0) = "
      "{:.4g} {:+.4g}j.",
      at_w0.real(), at_w0.imag());
  figures.push_back(n);
  return figures;
}

// Pole map, |G(jw)| and coefficient diagram of the stored polynomials (at most kMaxCurves).
std::vector<GnuplotFigure> polynomial_figures(const storage::Database& db, const SweepInfo& sweep) {
  const std::string label_sql =
      sweep.family == "pendubot" ? "linearization || ' ' || design" : "design || ' ' || base || ' n=' || \"order\" || ' k=' || round(k, 3)";
  storage::Statement s = db.prepare(fmt::format(
      "SELECT {}, polynomial FROM {} WHERE sweep = ? AND polynomial IS NOT NULL AND status = 'ok' GROUP BY polynomial "
      "ORDER BY min(point_index)",
      label_sql, sweep.view));
  s.bind(1, sweep.name);
  std::vector<std::pair<std::string, std::string>> all;
  while (s.step()) all.emplace_back(s.column_text(0), s.column_text(1));
  // At most kMaxCurves, evenly spread over the sweep (first and last included).
  std::vector<std::pair<std::string, Polynomial>> polys;
  const std::size_t n = all.size(), shown_count = std::min(n, kMaxCurves);
  for (std::size_t i = 0; i < shown_count; ++i) {
    const std::size_t at = shown_count == 1 ? 0 : i * (n - 1) / (shown_count - 1);
    polys.emplace_back(all[at].first, Polynomial::from_highest_first(parse_number_list(all[at].second, "polynomial")));
  }
  std::vector<GnuplotFigure> figures;
  if (polys.empty()) return figures;
  GnuplotFigure poles, freq, cdm;
  poles.name = figure_stem(sweep.name, "pole-map");
  poles.title = fmt::format("{}: closed-loop poles", sweep.name);
  poles.xlabel = "Re s";
  poles.ylabel = "Im s";
  poles.extra = {"set xzeroaxis lt -1", "set yzeroaxis lt -1"};
  freq.name = figure_stem(sweep.name, "frequency-response");
  freq.title = fmt::format("{}: |G(jw)|, G = a_0 / P(s)", sweep.name);
  freq.xlabel = "w (rad/s)";
  freq.ylabel = "|G(jw)| (dB)";
  freq.log_x = true;
  cdm.name = figure_stem(sweep.name, "coefficient-diagram");
  cdm.title = fmt::format("{}: coefficient diagram", sweep.name);
  cdm.xlabel = "i (power of s)";
  cdm.ylabel = "log10 a_i";
  cdm.extra = {"set xtics 1"};
  double w_hi = 0.0, w_lo = INFINITY;
  std::vector<std::vector<Complex>> roots;
  for (const auto& [label, p] : polys) {
    roots.push_back(p.roots());
    for (const auto& r : roots.back()) w_hi = std::max(w_hi, std::abs(r)), w_lo = std::min(w_lo, std::abs(r));
  }
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const auto& [label, p] = polys[i];
    Series pole{label, "points", {}, static_cast<int>(1 + i % 12)};
    for (const auto& r : roots[i]) pole.rows.push_back({r.real(), r.imag()});
    poles.series.push_back(pole);
    Series mag{label, "lines", {}, 7};
    const double a0 = p.coefficient(0);
    for (double w : logspace(0.01 * std::max(w_lo, 1e-6), 100.0 * std::max(w_hi, 1e-6), 400)) {
      mag.rows.push_back({w, 20.0 * std::log10(std::abs(a0 / p.evaluate(Complex(0.0, w))))});
    }
    freq.series.push_back(mag);
    Series coefficients{label, "linespoints", {}, 7};
    for (int k = 0; k <= p.degree(); ++k) coefficients.rows.push_back({static_cast<double>(k), std::log10(std::abs(p.coefficient(k)))});
    cdm.series.push_back(coefficients);
  }
  freq.extra = {"set yrange [-60:*]"};
  const std::string shown = fmt::format("{} of the sweep's {} distinct stable polynomial(s)", polys.size(), n);
  poles.caption = "Roots of the stored closed-loop polynomials (" + shown + ").";
  freq.caption = "Magnitude of G = a_0/P(jw) (" + shown + "); a monotone curve has no resonant peak.";
  cdm.caption = "Coefficient diagram (log10 a_i against i, as in CDM): the curvature of each line is set by the "
                "stability indices / characteristic ratios (" + shown + ").";
  figures = {poles, freq, cdm};
  return figures;
}

}  // namespace

std::vector<GnuplotFigure> design_figures(const storage::Database& db, const SweepInfo& sweep) {
  if (sweep.family == "disturbance") return didf_locus(db, sweep);
  return polynomial_figures(db, sweep);
}

}  // namespace ctrlsweep::reports
