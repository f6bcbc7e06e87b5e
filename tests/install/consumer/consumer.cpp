// Uses the installed engine as a library: a second-order loop's step and frequency
// metrics against their closed forms, and a CRA design's characteristic ratios.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <ctrlsweep/engine/design/characteristic_ratios.hpp>
#include <ctrlsweep/engine/design/cra.hpp>
#include <ctrlsweep/engine/transient/transient_analysis.hpp>

int main() {
  using namespace ctrlsweep;
  int failures = 0;
  const auto expect_near = [&](const char* what, double value, double expected, double tolerance) {
    const bool ok = std::abs(value - expected) <= tolerance;
    std::printf("%-28s %.9g (expected %.9g) %s\n", what, value, expected, ok ? "ok" : "WRONG");
    if (!ok) ++failures;
  };
  // wn^2 / (s^2 + 2 zeta wn s + wn^2), zeta = 0.5, wn = 2.
  const double zeta = 0.5, wn = 2.0;
  const TransientAnalysis loop =
      analyze_transient(TransferFunction(Polynomial{wn * wn}, Polynomial{wn * wn, 2 * zeta * wn, 1.0}));
  expect_near("overshoot_pct", loop.step.overshoot_pct,
              100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta)), 1e-6);
  expect_near("peak_time", loop.step.peak_time, std::numbers::pi / (wn * std::sqrt(1 - zeta * zeta)), 1e-6);
  const double z2 = zeta * zeta, c = std::pow(10.0, 0.3);
  expect_near("bandwidth (-3 dB)", loop.frequency.bandwidth,
              wn * std::sqrt(1 - 2 * z2 + std::sqrt((1 - 2 * z2) * (1 - 2 * z2) + c - 1)), 1e-8);
  // A CRA target polynomial: its first characteristic ratio a_1^2 / (a_0 a_2) is the
  // design's alpha, its time constant a_1 / a_0 the design's tau.
  const Polynomial p = cra_polynomial({.order = 4, .alpha = 2.5, .tau = 1.5});
  const std::vector<double>& a = p.coefficients();
  expect_near("alpha_1", a.at(1) * a.at(1) / (a.at(0) * a.at(2)), 2.5, 1e-12);
  expect_near("tau", a.at(1) / a.at(0), 1.5, 1e-12);
  expect_near("alpha_1 (engine)", coefficient_ratios(p).alpha.at(0), 2.5, 1e-12);
  return failures == 0 ? 0 : 1;
}
