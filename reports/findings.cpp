#include "reports/findings.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/disturbance/didf_design.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep::reports {
namespace {

using storage::Database;
using storage::Statement;

// A claim whose conditions no stored point meets: `missing` says which points it needs.
Finding not_tested(std::string claim, const std::string& missing, const std::string& spec) {
  return {std::move(claim), "not tested",
          fmt::format("Not tested: no points with {} in this database; sweeps/specs/{} has them.", missing, spec)};
}

// A small deviation for people: "0 (exact)", "3.2e-09", "0.0123".
std::string deviation(double x) {
  if (x == 0.0) return "0 (exact)";
  return std::abs(x) < 1e-3 ? fmt::format("{:.1e}", x) : fmt::format("{:.3g}", x);
}

double value(const Statement& s, int c) { return s.is_null(c) ? NAN : s.column_double(c); }

Finding theorem1(const Database& db) {
  const std::string claim =
      "Theorem 1: pulsatance scaling a'_i = k^(n-i) a_i gives y'(t) = y(kt): the overshoot is unchanged and "
      "every time scales by 1/k.";
  Statement s = db.prepare(
      "SELECT base, k, overshoot_pct, rise_time, settling_time FROM v_transient WHERE design = 'scaled' AND "
      "scaling = 'pulsatance' AND status = 'ok' ORDER BY base, k");
  std::map<std::string, std::vector<std::array<double, 4>>> by_base;
  while (s.step()) by_base[s.column_text(0)].push_back({value(s, 1), value(s, 2), value(s, 3), value(s, 4)});
  // The claim compares responses of one polynomial at different k.
  std::erase_if(by_base, [](const auto& entry) { return entry.second.size() < 2; });
  if (by_base.empty()) {
    return not_tested(claim, "pulsatance scaling of one polynomial at two or more k (status ok)",
                      "cra_theorem1_family.toml");
  }
  double overshoot_spread = 0.0, time_error = 0.0;
  int points = 0;
  double k_min = INFINITY, k_max = -INFINITY;
  for (const auto& [base, rows] : by_base) {
    const auto& ref = rows.front();
    for (const auto& r : rows) {
      overshoot_spread = std::max(overshoot_spread, std::abs(r[1] - ref[1]));
      time_error = std::max({time_error, std::abs(r[2] * r[0] / (ref[2] * ref[0]) - 1.0),
                             std::abs(r[3] * r[0] / (ref[3] * ref[0]) - 1.0)});
      k_min = std::min(k_min, r[0]);
      k_max = std::max(k_max, r[0]);
      ++points;
    }
  }
  const bool holds = overshoot_spread < 1e-6 && time_error < 1e-6;
  return {claim, holds ? "holds" : "fails",
          fmt::format("{} points on {} polynomial(s), k in [{:.3g}, {:.3g}]: the overshoot varies by at most {} "
                      "percentage points and k t_r, k t_s by at most {} relative.",
                      points, by_base.size(), k_min, k_max, deviation(overshoot_spread), deviation(time_error))};
}

Finding theorem2(const Database& db) {
  const std::string claim =
      "Theorem 2: ratio scaling alpha'_i = k alpha_i (tau kept) makes the overshoot decrease as k grows.";
  Statement s = db.prepare(
      "SELECT base, k, overshoot_pct, status FROM v_transient WHERE design = 'scaled' AND scaling = 'ratio' "
      "ORDER BY base, k");
  std::map<std::string, std::vector<std::pair<double, double>>> by_base;
  std::map<std::string, int> failed;
  while (s.step()) {
    if (s.column_text(3) != "ok") {
      ++failed[s.column_text(0)];
      continue;
    }
    by_base[s.column_text(0)].push_back({value(s, 1), value(s, 2)});
  }
  std::erase_if(by_base, [](const auto& entry) { return entry.second.size() < 2; });
  if (by_base.empty()) {
    return not_tested(claim, "ratio scaling of one polynomial at two or more k (status ok)",
                      "cra_theorem2_families.toml");
  }
  int holding = 0;
  std::vector<std::string> parts;
  for (const auto& [base, rows] : by_base) {
    double first_increase = NAN;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i].second > rows[i - 1].second + 1e-9) {
        first_increase = rows[i].first;
        break;
      }
    }
    const bool ok = std::isnan(first_increase);
    holding += ok;
    parts.push_back(fmt::format("{} {} for k in [{:.3g}, {:.3g}] (overshoot {:.3g} % -> {:.3g} %{}{})", base,
                                ok ? "holds" : "fails", rows.front().first, rows.back().first, rows.front().second,
                                rows.back().second, ok ? "" : fmt::format(", first rise at k = {:.3g}", first_increase),
                                failed[base] ? fmt::format(", {} unstable point(s)", failed[base]) : ""));
  }
  const int n = static_cast<int>(by_base.size());
  return {claim, holding == n ? "holds" : holding == 0 ? "fails" : "mixed",
          fmt::format("Monotone on {}/{} example polynomial(s): {}.", holding, n, fmt::join(parts, "; "))};
}

Finding cra_vs_cdm(const Database& db) {
  const std::string claim =
      "CRA (alpha = 2.45, tau = 1) against CDM's standard form (tau = 1) across the order: overshoot and settling "
      "time per order.";
  Statement s = db.prepare(
      "SELECT \"order\", design, avg(overshoot_pct), avg(settling_time) FROM v_transient WHERE design IN ('cra', 'cdm') "
      "AND status = 'ok' AND abs(tau - 1) < 1e-9 AND scaling = 'ratio' AND abs(k - 1) < 1e-12 GROUP BY 1, 2 ORDER BY 1, 2");
  std::map<int, std::map<std::string, std::pair<double, double>>> by_order;
  while (s.step()) by_order[static_cast<int>(s.column_int(0))][s.column_text(1)] = {value(s, 2), value(s, 3)};
  std::vector<std::vector<std::string>> table = {
      {"order", "CRA overshoot (%)", "CDM overshoot (%)", "CRA settling time (s)", "CDM settling time (s)", "settles faster"}};
  int cra_faster = 0, compared = 0;
  double max_overshoot = 0.0;
  for (const auto& [order, designs] : by_order) {
    if (!designs.count("cra") || !designs.count("cdm")) continue;
    const auto& a = designs.at("cra");
    const auto& c = designs.at("cdm");
    ++compared;
    cra_faster += a.second < c.second;
    max_overshoot = std::max({max_overshoot, a.first, c.first});
    table.push_back({std::to_string(order), fmt::format("{:.3g}", a.first), fmt::format("{:.3g}", c.first),
                     fmt::format("{:.3g}", a.second), fmt::format("{:.3g}", c.second),
                     !std::isfinite(a.second) || !std::isfinite(c.second) ? "n/a"
                     : a.second < c.second                                ? "CRA"
                     : c.second < a.second                                ? "CDM"
                                                                          : "equal"});
  }
  if (compared == 0) {
    return not_tested(claim, "CRA and CDM designs of the same order (tau = 1, unscaled)", "cra_vs_cdm_orders.toml");
  }
  return {claim, "measured",
          fmt::format("CRA settles faster at {}/{} orders; the largest overshoot of either is {:.3g} % (per order in "
                      "the table).",
                      cra_faster, compared, max_overshoot),
          std::move(table)};
}

// Table 1 of the CRA paper as printed (two decimals; k = 1.1, the proposed method's scaling):
// Kt at TOP, Km at MID, for the dominant-pole, CDM, CRA and proposed designs.
struct PrintedGains {
  const char* linearization;
  const char* design;
  std::array<const char*, 4> gains;
};
constexpr PrintedGains kTable1[] = {
    {"top", "dominant", {"-10.20", "-2.27", "-14.07", "-1.95"}}, {"mid", "dominant", {"9.68", "1.63", "14.07", "1.94"}},
    {"top", "cdm", {"-4.06", "-1.15", "-8.01", "-0.96"}},        {"mid", "cdm", {"3.70", "0.78", "8.01", "0.96"}},
    {"top", "cra", {"-5.24", "-1.44", "-9.13", "-1.21"}},        {"mid", "cra", {"4.77", "0.98", "9.13", "1.21"}},
    {"top", "proposed", {"-6.15", "-1.57", "-10.00", "-1.29"}},  {"mid", "proposed", {"5.59", "1.01", "10.00", "1.29"}},
};

// One unit in the last printed place: the printed value is the computed one rounded or
// truncated to its digits (the paper does both), so they differ by less than that.
double last_place(std::string_view printed) {
  const std::size_t point = printed.find('.');
  const int decimals = point == std::string_view::npos ? 0 : static_cast<int>(printed.size() - point - 1);
  return std::pow(10.0, -decimals);
}

Finding pendubot_table(const Database& db) {
  const std::string claim =
      "Pendubot Table 1: the state-feedback gains K of the dominant-pole, CDM, CRA and proposed (k = 1.1) designs at "
      "the TOP and MID linearizations are the printed ones, each to the last printed digit.";
  Statement s = db.prepare(
      "SELECT linearization, design, k1, k2, k3, k4 FROM v_pendubot WHERE status = 'ok' AND abs(k - 1.1) < 1e-9 "
      "GROUP BY linearization, design");
  std::map<std::pair<std::string, std::string>, std::array<double, 4>> stored;
  while (s.step()) stored[{s.column_text(0), s.column_text(1)}] = {value(s, 2), value(s, 3), value(s, 4), value(s, 5)};
  std::vector<std::vector<std::string>> table = {
      {"linearization", "design", "K printed", "K stored", "largest difference / last printed place"}};
  std::vector<std::string> missing, off;
  double worst = 0.0;
  int matched = 0;
  for (const PrintedGains& row : kTable1) {
    const auto it = stored.find({row.linearization, row.design});
    if (it == stored.end()) {
      missing.push_back(fmt::format("{} {}", row.linearization, row.design));
      continue;
    }
    ++matched;
    double row_worst = 0.0;  // in units of the last printed place
    std::vector<std::string> computed;
    for (int i = 0; i < 4; ++i) {
      const std::string_view printed = row.gains[static_cast<std::size_t>(i)];
      const double difference = std::abs(it->second[static_cast<std::size_t>(i)] - std::stod(std::string(printed)));
      row_worst = std::max(row_worst, difference / last_place(printed));
      computed.push_back(fmt::format("{:.4f}", it->second[static_cast<std::size_t>(i)]));
    }
    worst = std::max(worst, row_worst);
    if (!(row_worst < 1.0)) off.push_back(fmt::format("{} {}", row.linearization, row.design));
    table.push_back({row.linearization, row.design, fmt::format("[{}]", fmt::join(row.gains, ", ")),
                     fmt::format("[{}]", fmt::join(computed, ", ")), fmt::format("{:.2f}", row_worst)});
  }
  if (matched == 0) {
    return not_tested(claim, "the TOP or MID linearization at k = 1.1 under the Table 1 designs", "pendubot_table1.toml");
  }
  const std::string verdict = !off.empty() ? "fails" : missing.empty() ? "holds" : "mixed";
  return {claim, verdict,
          fmt::format("{} of the table's {} rows stored; the largest difference is {:.2f} of the last printed place "
                      "(the claim: below 1){}{}.",
                      matched, std::size(kTable1), worst,
                      off.empty() ? "" : fmt::format("; off: {}", fmt::join(off, ", ")),
                      missing.empty() ? "" : fmt::format("; not in the database: {}", fmt::join(missing, ", "))),
          std::move(table)};
}

Finding didf_vs_adaptive(const Database& db) {
  const std::string claim =
      "DIDF with the coefficients designed at w0 = 100 rad/s (and the paper's manual -100, -3) against adaptive "
      "cancellation across w_d = 50-150 rad/s (Example 1).";
  // The sweep with the most points spanning 50-150 rad/s; designed coefficients (math, l = 1).
  const std::string where =
      "scenario = 'didf_ex1' AND injection = 'subtract' AND profile = 'constant' AND "
      "(method NOT IN ('didf', 'didf_averaged') OR (design = 'math' AND abs(l - 1) < 1e-12))";
  const auto chosen = db.scalar_text(
      "SELECT sweep FROM v_disturbance WHERE " + where +
      " GROUP BY sweep HAVING min(w_d) <= 50 AND max(w_d) >= 150 AND count(DISTINCT method) > 1 ORDER BY count(*) DESC LIMIT 1");
  if (!chosen) {
    return not_tested(claim, "Example 1 over w_d from 50 to 150 rad/s with two or more methods (subtract, designed)",
                      "didf_ex1_frequency.toml");
  }
  Statement s = db.prepare(
      "SELECT sweep, method, count(*), sum(status = 'ok'), avg(CASE WHEN status = 'ok' THEN attenuation_db END), "
      "max(CASE WHEN status = 'ok' THEN attenuation_db END), min(w_d), max(w_d) FROM v_disturbance WHERE sweep = ? AND " +
      where + " GROUP BY method ORDER BY 5");
  s.bind(1, *chosen);
  // Rows by mean attenuation, best first; a method none of whose points is ok (no mean)
  // last.
  std::vector<std::pair<double, std::vector<std::string>>> rows;
  const auto row = [&](Statement& r, const std::string& coefficients) {
    const double mean = value(r, 4);
    rows.push_back({std::isfinite(mean) ? mean : INFINITY,
                    {r.column_text(1), coefficients, r.column_text(0), std::isfinite(mean) ? fmt::format("{:.1f}", mean) : "n/a",
                     std::isfinite(value(r, 5)) ? fmt::format("{:.1f}", value(r, 5)) : "n/a",
                     fmt::format("{} of {}", r.column_int(3), r.column_int(2))}});
  };
  std::string didf;
  while (s.step()) {
    const bool is_didf = s.column_text(1) == "didf";
    row(s, is_didf || s.column_text(1) == "didf_averaged" ? "designed" : "n/a");
    if (is_didf && std::isfinite(value(s, 4))) didf = fmt::format("; the dithered DIDF {:.1f} dB", value(s, 4));
  }
  // The manual coefficients over the same range, when a sweep has them.
  Statement manual = db.prepare(
      "SELECT sweep, method, count(*), sum(status = 'ok'), avg(CASE WHEN status = 'ok' THEN attenuation_db END), "
      "max(CASE WHEN status = 'ok' THEN attenuation_db END) FROM v_disturbance WHERE scenario = 'didf_ex1' AND "
      "injection = 'subtract' AND profile = 'constant' AND design = 'manual' AND abs(kp + 100) < 1e-9 AND "
      "abs(kq + 3) < 1e-9 AND abs(l - 1) < 1e-12 GROUP BY sweep, method HAVING min(w_d) <= 50 AND max(w_d) >= 150 "
      "ORDER BY 5");
  bool manual_rows = false;
  while (manual.step()) {
    row(manual, "manual (-100, -3)");
    manual_rows = true;
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::vector<std::string>> table = {
      {"method", "coefficients", "sweep", "mean attenuation (dB)", "worst (dB)", "points ok"}};
  for (auto& [mean, cells] : rows) table.push_back(std::move(cells));
  const std::string best = !rows.empty() && std::isfinite(rows.front().first)
                               ? fmt::format("{} (mean {:.1f} dB)", table[1][0], rows.front().first)
                               : std::string("no method with an ok point");
  return {claim, "measured",
          fmt::format("Sweep {}, attenuation relative to the uncompensated loop over the whole range, best first in "
                      "the table: {}{}.{}",
                      *chosen, best, didf,
                      manual_rows ? std::string()
                                  : std::string(" (Manual coefficients: run sweeps/specs/didf_ex1_frequency_manual.toml.)")),
          std::move(table)};
}

Finding injection_sign(const Database& db) {
  const std::string claim =
      "DIDF injection sign: the paper's simulations use u = v + d - u_d (subtract); its design equations assume + u_d (add), "
      "under which the designed kp, kq = -2, -1 put the loop on the stability boundary (the disturbance resonates) "
      "and the manual -100, -3 are unstable.";
  Statement s = db.prepare(
      "SELECT injection, kp, kq, status, residual_amplitude, baseline_amplitude, shifter FROM v_disturbance WHERE "
      "scenario = 'didf_ex1' AND method = 'didf' AND profile = 'constant' AND abs(w_d - 100) < 1e-9 AND abs(w0 - 100) < "
      "1e-9 AND abs(l - 1) < 1e-12 AND ((abs(kp + 2) < 1e-9 AND abs(kq + 1) < 1e-9) OR (abs(kp + 100) < 1e-9 AND "
      "abs(kq + 3) < 1e-9)) GROUP BY injection, round(kp), round(kq), shifter ORDER BY injection DESC, kp DESC, shifter");
  std::vector<std::string> parts;
  bool boundary = false, manual_unstable = false, subtract_helps = false;
  bool have_subtract = false, have_add_designed = false, have_add_manual = false;
  const disturbance::FeedbackLoop loop = disturbance::scenario_loop("didf_ex1", 5.0);
  while (s.step()) {
    const std::string injection = s.column_text(0), status = s.column_text(3);
    const double kp = value(s, 1), kq = value(s, 2), residual = value(s, 4), baseline = value(s, 5);
    // The claim is the design's, exact with the all-pass shifter (unit gain and +90
    // degrees at w0); rows with the derivative shifter are shown, not judged.
    const bool allpass = s.column_text(6) == "allpass";
    const bool add = injection == "add" && allpass;
    have_subtract = have_subtract || injection == "subtract";
    have_add_designed = have_add_designed || (add && kp == -2.0);
    have_add_manual = have_add_manual || (add && kp == -100.0);
    if (status == "ok") {
      parts.push_back(fmt::format("{} ({:.0f}, {:.0f}, {}): residual {:.4g} = {:.2f} x baseline", injection, kp, kq,
                                  s.column_text(6), residual, residual / baseline));
    } else {
      parts.push_back(fmt::format("{} ({:.0f}, {:.0f}, {}): {}", injection, kp, kq, s.column_text(6), status));
    }
    if (add) {
      // The averaged loop's roots with the real phase shifter (the engine's root locus in
      // l): on the boundary, its crossing lies at the stored l = 1 and at w_d = 100 rad/s,
      // and the simulation resonates (its residual grows past the baseline without
      // diverging within the run); unstable, its largest real part at l = 1 is positive
      // and the simulation diverges.
      const auto shifter = disturbance::parse_phase_shifter(s.column_text(6));
      const disturbance::RootLocusResult locus = disturbance::didf_root_locus(
          loop, kp, kq, 100.0, disturbance::Injection::kAdd, shifter, {0.5, 0.9, 1.0 - 1e-3, 1.0 + 1e-3, 1.1, 2.0});
      if (kp == -2.0) {
        const auto& crossing = locus.real_crossing;
        const bool on_boundary =
            crossing && std::abs(crossing->l - 1.0) <= 1e-6 && std::abs(crossing->frequency - 100.0) <= 1e-4;
        parts.back() += crossing ? fmt::format(" (the roots cross the imaginary axis at l = {:.7g}, {:.6g} rad/s)",
                                               crossing->l, crossing->frequency)
                                 : " (the roots do not cross the imaginary axis for l in [0.5, 2])";
        boundary = on_boundary && status == "ok" && residual > 2.0 * baseline;
      } else {
        const double max_real = locus.points[2].real_max_real;  // l just below 1
        parts.back() += fmt::format(" (largest real part {:.4g} 1/s at l = 1)", max_real);
        manual_unstable = max_real > 0.0 && status == "diverged";
      }
    }
    if (injection == "subtract" && status == "ok" && residual < baseline) subtract_helps = true;
  }
  // The claim contrasts the two signs: each of its three parts needs its own points.
  std::vector<std::string> missing;
  if (!have_subtract) missing.push_back("injection = subtract");
  if (!have_add_designed) missing.push_back("injection = add and (kp, kq) = (-2, -1)");
  if (!have_add_manual) missing.push_back("injection = add and (kp, kq) = (-100, -3)");
  if (!missing.empty()) {
    return not_tested(claim,
                      fmt::format("{} (dithered DIDF, Example 1, w_d = w0 = 100 rad/s, l = 1, the all-pass shifter for add)", fmt::join(missing, ", nor ")),
                      "didf_ex1_time_responses.toml");
  }
  return {claim, boundary && manual_unstable && subtract_helps ? "holds" : "fails",
          fmt::format("Dithered DIDF at w_d = 100 rad/s, 1 s: {}.", fmt::join(parts, "; "))};
}

Finding ex2_nominal(const Database& db) {
  const std::string claim =
      "DIDF Example 2's printed gain: with the printed kc = 50 the nominal loop of Example 2 is unstable (stable only for kc below about "
      "11), so the scenario defaults to kc = 5.";
  // Per stored gain: its status, and from a stable loop's gain margin the exact limit
  // (L scales with kc, so the loop stays stable up to kc 10^(GM/20)).
  Statement s = db.prepare("SELECT kc, status, message, gain_margin_db FROM v_disturbance WHERE scenario = 'didf_ex2' AND "
                           "method = 'none' GROUP BY kc ORDER BY kc");
  struct Gain {
    double kc;
    std::string status;
  };
  std::vector<Gain> gains;
  std::vector<std::string> parts;
  std::optional<double> limit;
  while (s.step()) {
    const double kc = value(s, 0);
    const std::string status = s.column_text(1);
    gains.push_back({kc, status});
    parts.push_back(status == "unstable_nominal" ? fmt::format("kc = {:.4g}: unstable_nominal ({})", kc, s.column_text(2))
                                                 : fmt::format("kc = {:.4g}: {}", kc, status));
    const double margin = value(s, 3);
    if (status == "ok" && std::isfinite(margin) && !limit) limit = kc * std::pow(10.0, margin / 20.0);
  }
  const auto stored = [&](double kc) {
    return std::find_if(gains.begin(), gains.end(), [&](const Gain& g) { return g.kc == kc; });
  };
  if (stored(50.0) == gains.end() || stored(5.0) == gains.end()) {
    return not_tested(claim,
                      fmt::format("method none on Example 2 at {}",
                                  stored(50.0) == gains.end() && stored(5.0) == gains.end() ? "kc = 50 and kc = 5"
                                  : stored(50.0) == gains.end()                           ? "the printed kc = 50"
                                                                                          : "the default kc = 5"),
                      "didf_ex2_printed_gain.toml");
  }
  // "About 11": the limit rounds to 11; every stored gain on its side of it.
  const bool printed_unstable = stored(50.0)->status == "unstable_nominal", default_stable = stored(5.0)->status == "ok";
  const bool about_eleven = limit && std::lround(*limit) == 11;
  std::vector<std::string> against;
  for (const Gain& g : gains) {
    if (limit && (g.kc < *limit) != (g.status == "ok")) against.push_back(fmt::format("kc = {:.4g} is {}", g.kc, g.status));
  }
  const bool holds = printed_unstable && default_stable && about_eleven && against.empty();
  std::string evidence = fmt::format("{}. ", fmt::join(parts, "; "));
  evidence += limit ? fmt::format("The stored gain margin puts the stability limit at kc = {:.4g} ({}){}.", *limit,
                                  about_eleven ? "about 11" : "not about 11",
                                  against.empty() ? "; every stored gain is on its side of it"
                                                  : ", but " + fmt::format("{}", fmt::join(against, ", ")))
                    : std::string("No stable stored gain has a gain margin: the limit is not known.");
  return {claim, holds ? "holds" : "fails", evidence};
}

}  // namespace

std::vector<Finding> compute_findings(const Database& db) {
  return {theorem1(db), theorem2(db), cra_vs_cdm(db), pendubot_table(db), didf_vs_adaptive(db), injection_sign(db),
          ex2_nominal(db)};
}

}  // namespace ctrlsweep::reports
