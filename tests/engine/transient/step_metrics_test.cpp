#include "engine/transient/step_metrics.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "tests/engine/transient/reference_step.hpp"

namespace ctrlsweep {
namespace {

using testing::Cplx;

// Tolerances: 0.01 percentage points (overshoot), 0.1 % relative (times).
void expect_time_near(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-3 * std::abs(expected) + 1e-9) << what;
}

StepMetrics metrics_of(const std::vector<double>& num, const std::vector<double>& den) {
  return step_metrics(simulate_step(TransferFunction(Polynomial::from_highest_first(num),
                                                     Polynomial::from_highest_first(den))));
}

TEST(StepMetrics, FirstOrderMatchesClosedForm) {
  // G = a/(s+a): y = 1 - e^{-a t}; Tr = ln 9 / a, Ts = ln 50 / a, no overshoot.
  const double a = 3.0;
  const StepMetrics m = metrics_of({a}, {1.0, a});
  EXPECT_NEAR(m.final_value, 1.0, 1e-12);
  EXPECT_NEAR(m.rise_time, std::log(9.0) / a, 1e-10);
  EXPECT_NEAR(m.settling_time, std::log(50.0) / a, 1e-10);
  EXPECT_NEAR(m.transient_time, std::log(50.0) / a, 1e-10);
  EXPECT_EQ(m.overshoot_pct, 0.0);
  EXPECT_EQ(m.undershoot_pct, 0.0);
  EXPECT_NEAR(m.settling_min, 0.9, 1e-10);
  EXPECT_EQ(m.peak, 1.0);
  EXPECT_TRUE(std::isinf(m.peak_time));
}

class SecondOrder : public ::testing::TestWithParam<double> {};

TEST_P(SecondOrder, MatchesAnalyticFormulas) {
  const double zeta = GetParam(), wn = 2.0;
  const StepMetrics m = metrics_of({wn * wn}, {1.0, 2 * zeta * wn, wn * wn});
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  const double phi = std::acos(zeta);
  const auto y = [&](double t) {
    return 1 - std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta);
  };
  // Overshoot and peak time are closed-form.
  const double overshoot = 100.0 * std::exp(-zeta * std::numbers::pi / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(m.overshoot_pct, overshoot, 1e-6);
  EXPECT_NEAR(m.peak_time, std::numbers::pi / wd, 1e-7);
  EXPECT_NEAR(m.peak, 1 + overshoot / 100, 1e-9);
  EXPECT_NEAR(m.settling_max, 1 + overshoot / 100, 1e-9);
  // Rise time: bisection on the analytic response (monotone before the peak).
  const auto solve = [&](double level) {
    double lo = 0, hi = std::numbers::pi / wd;
    for (int i = 0; i < 200; ++i) ((y(0.5 * (lo + hi)) < level) ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  EXPECT_NEAR(m.rise_time, solve(0.9) - solve(0.1), 1e-9);
  // Settling time: last exit from the 2 % band, by a dense scan plus bisection.
  double last = 0;
  const double dt = 1e-4;
  for (double t = 0; t < 40; t += dt) if (std::abs(y(t) - 1) > 0.02) last = t;
  double lo = last, hi = last + dt;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::abs(y(mid) - 1) > 0.02 ? lo : hi) = mid;
  }
  EXPECT_NEAR(m.settling_time, 0.5 * (lo + hi), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Damping, SecondOrder, ::testing::Values(0.05, 0.2, 0.4, 0.5, 0.7, 0.9));

struct RandomCase {
  std::vector<double> num;
  std::vector<Cplx> poles;
};

// Random stable systems, orders 1-10, with and without zeros, poles spread up to two
// decades, some lightly damped. Seeded, so failures reproduce.
std::vector<RandomCase> random_cases() {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<RandomCase> cases;
  for (int i = 0; i < 60; ++i) {
    const int order = 1 + i % 10;
    RandomCase c;
    while (static_cast<int>(c.poles.size()) < order) {
      const double magnitude = std::pow(10.0, 2.0 * unit(rng) - 0.5);
      if (order - static_cast<int>(c.poles.size()) >= 2 && unit(rng) < 0.6) {
        const double zeta = 0.05 + 0.9 * unit(rng);
        const Cplx p(-zeta * magnitude, magnitude * std::sqrt(1 - zeta * zeta));
        c.poles.push_back(p);
        c.poles.push_back(std::conj(p));
      } else {
        c.poles.push_back(Cplx(-magnitude, 0.0));
      }
    }
    const std::vector<double> den = testing::expand_roots(c.poles);
    const double dc_scale = den.back();
    switch (i % 3) {
      case 0: c.num = {dc_scale}; break;  // all-pole, unit DC gain
      case 1: {                            // one LHP zero
        const double z = std::pow(10.0, 2.0 * unit(rng) - 0.5);
        c.num = {dc_scale / z, dc_scale};
        break;
      }
      default: {                           // non-minimum-phase zero (undershoot)
        const double z = std::pow(10.0, 2.0 * unit(rng) - 0.5);
        c.num = {-dc_scale / z, dc_scale};
        break;
      }
    }
    if (static_cast<int>(c.num.size()) > order + 1) c.num = {dc_scale};
    cases.push_back(c);
  }
  return cases;
}

TEST(StepMetrics, RandomSystemsMatchIndependentDenseReference) {
  for (const RandomCase& c : random_cases()) {
    const std::vector<double> den = testing::expand_roots(c.poles);
    SCOPED_TRACE(::testing::Message() << "order " << c.poles.size() << ", num degree "
                                      << c.num.size() - 1);
    const StepResponse response = simulate_step(TransferFunction(
        Polynomial::from_highest_first(c.num), Polynomial::from_highest_first(den)));
    const StepMetrics m = step_metrics(response);
    const testing::ReferenceStep reference(c.num, c.poles);
    const testing::ReferenceInfo r =
        testing::reference_stepinfo(reference, reference.dc, response.horizon(), 600000);
    EXPECT_NEAR(m.final_value, reference.dc, 1e-9 * std::abs(reference.dc));
    EXPECT_NEAR(m.overshoot_pct, r.overshoot_pct, 0.01);
    EXPECT_NEAR(m.undershoot_pct, r.undershoot_pct, 0.01);
    expect_time_near(m.rise_time, r.rise_time, "rise_time");
    expect_time_near(m.settling_time, r.settling_time, "settling_time");
    expect_time_near(m.transient_time, r.transient_time, "transient_time");
    if (r.overshoot_pct > 1e-6) {
      EXPECT_NEAR(m.peak, r.peak, 1e-6 * r.peak);
      expect_time_near(m.peak_time, r.peak_time, "peak_time");
    } else if (r.undershoot_pct < 100.0) {
      // Monotone approach: the supremum is yfinal, reached as t -> infinity.
      EXPECT_NEAR(m.peak, std::abs(reference.dc), 1e-9 * std::abs(reference.dc));
      EXPECT_TRUE(std::isinf(m.peak_time));
    }
    EXPECT_NEAR(m.settling_min, r.settling_min, 1e-6 * std::abs(reference.dc));
    EXPECT_NEAR(m.settling_max, r.settling_max, 1e-6 * std::abs(reference.dc));
  }
}

TEST(StepMetrics, FastRightHalfPlaneZeroDipIsFound) {
  // Zero at s = +7 against poles of magnitude <= 0.87: a 0.0156 % dip lasting ~0.5 s that a
  // pole-only sampling step (~0.58 s) would step over.
  const std::vector<double> num{-0.01335844137008332, 0.0936219191753695};
  const std::vector<double> den{1.0, 1.0948043944968446, 0.30810632189189857, 0.0936219191753695};
  const StepResponse response = simulate_step(
      TransferFunction(Polynomial::from_highest_first(num), Polynomial::from_highest_first(den)));
  const StepMetrics m = step_metrics(response);
  const std::vector<Cplx> poles = Polynomial::from_highest_first(den).roots();
  const testing::ReferenceStep reference(num, poles);
  const testing::ReferenceInfo r = testing::reference_stepinfo(reference, reference.dc, 2.0, 400000);
  EXPECT_GT(r.undershoot_pct, 0.015);
  EXPECT_NEAR(m.undershoot_pct, r.undershoot_pct, 1e-4);
}

TEST(StepMetrics, BriefFirstPassOverNinetyPercentCountsForTheRiseTime) {
  // A lightly damped pair (zeta ~ 0.01) and a right-half-plane zero: the first peak pokes
  // above 90 % between two samples; the rise time ends there, not at the next peak.
  const std::vector<double> num{-0.8143491542397773, 1.3667148104437543};
  const std::vector<double> den{1.0, 1.7913291228825818, 3.058428641232022, 4.31825543806224,
                                1.3667148104437543};
  const StepResponse response = simulate_step(
      TransferFunction(Polynomial::from_highest_first(num), Polynomial::from_highest_first(den)));
  const StepMetrics m = step_metrics(response);
  const testing::ReferenceStep reference(num, Polynomial::from_highest_first(den).roots());
  const testing::ReferenceInfo r = testing::reference_stepinfo(reference, reference.dc, 20.0, 400000);
  EXPECT_NEAR(m.rise_time, r.rise_time, 1e-3 * r.rise_time);
}

// peak_only gives the same extremes as the full metrics and leaves the crossing times
// NaN, for a response that settles (overshoot and none) and one that returns to zero.
TEST(StepMetrics, PeakOnlyGivesTheSamePeakAndNoTimes) {
  StepMetricsOptions peak_only;
  peak_only.peak_only = true;
  for (const auto& [num, den] : std::vector<std::pair<std::vector<double>, std::vector<double>>>{
           {{4.0}, {1.0, 1.2, 4.0}}, {{6.0}, {1.0, 6.0, 11.0, 6.0}}, {{2.0, 0.0}, {1.0, 3.0, 2.0}}, {{-3.0}, {1.0, 0.5, 1.5}}}) {
    const StepResponse response =
        simulate_step(TransferFunction(Polynomial::from_highest_first(num), Polynomial::from_highest_first(den)));
    const StepMetrics full = step_metrics(response), peak = step_metrics(response, 0, peak_only);
    EXPECT_EQ(peak.peak, full.peak);
    EXPECT_EQ(peak.peak_time, full.peak_time);
    EXPECT_EQ(peak.final_value, full.final_value);
    if (std::isnan(full.overshoot_pct)) {
      EXPECT_TRUE(std::isnan(peak.overshoot_pct));
    } else {
      EXPECT_EQ(peak.overshoot_pct, full.overshoot_pct);
      EXPECT_EQ(peak.undershoot_pct, full.undershoot_pct);
    }
    EXPECT_TRUE(std::isnan(peak.rise_time) && std::isnan(peak.settling_time) && std::isnan(peak.transient_time));
    EXPECT_FALSE(std::isnan(full.transient_time));
  }
}

TEST(StepMetrics, BiproperSystemStartsAtTheDirectFeedthrough) {
  // G = (0.5 s + 1)/(s + 1): y = 1 - 0.5 e^{-t}, y(0) = 0.5 already above 10 %.
  const StepMetrics m = metrics_of({0.5, 1.0}, {1.0, 1.0});
  EXPECT_NEAR(m.rise_time, std::log(5.0), 1e-9);  // t90 = ln 5, t10 = 0
  EXPECT_NEAR(m.settling_time, std::log(25.0), 1e-9);
}

TEST(StepMetrics, NegativeDcGainUsesTheDirectionOfTheFinalValue) {
  const StepMetrics positive = metrics_of({4.0}, {1.0, 0.8, 4.0});
  const StepMetrics negative = metrics_of({-4.0}, {1.0, 0.8, 4.0});
  EXPECT_NEAR(negative.final_value, -1.0, 1e-12);
  EXPECT_NEAR(negative.overshoot_pct, positive.overshoot_pct, 1e-9);
  EXPECT_NEAR(negative.rise_time, positive.rise_time, 1e-9);
  EXPECT_NEAR(negative.settling_time, positive.settling_time, 1e-9);
  EXPECT_NEAR(negative.settling_min, -positive.settling_max, 1e-9);
}

TEST(StepMetrics, UnstablePolynomialIsRejectedWithThePole) {
  try {
    metrics_of({1.0}, {1.0, -1.0, 2.0});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not asymptotically stable"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("0.5"), std::string::npos);
  }
  EXPECT_THROW(metrics_of({1.0}, {1.0, 0.0, 1.0}), InputError);  // marginal: poles +-j
}

}  // namespace
}  // namespace ctrlsweep
