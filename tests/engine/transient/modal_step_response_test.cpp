#include "engine/transient/modal_step_response.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "engine/catalog/transient_scenario.hpp"
#include "engine/common/input_error.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "tests/engine/transient/reference_step.hpp"

namespace ctrlsweep {
namespace {

using testing::Cplx;

TransferFunction tf_of(const std::vector<double>& num, const std::vector<double>& den) {
  return TransferFunction(Polynomial::from_highest_first(num), Polynomial::from_highest_first(den));
}

std::optional<ModalStepResponse> modal_of(const TransferFunction& tf) {
  return ModalStepResponse::simulate(tf, tf.poles());
}

// `order` stable poles with magnitudes 10^(lowest + decades u), u uniform in [0, 1); where
// two or more remain, half of the draws are a conjugate pair of damping ratio damping().
template <typename Damping>
std::vector<Cplx> random_poles(std::mt19937& rng, int order, double lowest, double decades, Damping damping) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Cplx> poles;
  while (static_cast<int>(poles.size()) < order) {
    const double magnitude = std::pow(10.0, decades * unit(rng) + lowest);
    if (order - static_cast<int>(poles.size()) >= 2 && unit(rng) < 0.5) {
      const double zeta = damping();
      poles.emplace_back(-zeta * magnitude, magnitude * std::sqrt(1 - zeta * zeta));
      poles.push_back(std::conj(poles.back()));
    } else {
      poles.emplace_back(-magnitude, 0.0);
    }
  }
  return poles;
}

TEST(ModalStepResponse, SamplesAndDerivativesAreTheAnalyticSecondOrderResponse) {
  const double zeta = 0.3, wn = 2.0;
  const auto r = modal_of(tf_of({wn * wn}, {1.0, 2 * zeta * wn, wn * wn}));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->modes(), 1);  // one conjugate pair
  const double wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
  const auto y = [&](double t) {
    return 1 - std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta);
  };
  const auto dy = [&](double t) {  // impulse response wn/sqrt(1-z^2) e^{-z wn t} sin(wd t)
    return wn / std::sqrt(1 - zeta * zeta) * std::exp(-zeta * wn * t) * std::sin(wd * t);
  };
  for (int k = 0; k < r->samples(); ++k) {
    const double t = r->times()[k];
    ASSERT_NEAR(r->values()[k], y(t), 1e-12) << "t = " << t;
    ASSERT_NEAR(r->slopes()[k], dy(t), 1e-12) << "t = " << t;
  }
  for (double t : {0.0, 0.123, 1.7, 5.5}) {
    const SignalJet j = r->at(t);
    EXPECT_NEAR(j.value, y(t), 1e-12);
    EXPECT_NEAR(j.slope, dy(t), 1e-12);
    const double sigma = zeta * wn;  // d/dt of the impulse response
    const double d2y = wn / std::sqrt(1 - zeta * zeta) * std::exp(-sigma * t) *
                       (wd * std::cos(wd * t) - sigma * std::sin(wd * t));
    EXPECT_NEAR(j.curvature, d2y, 1e-12);
  }
  EXPECT_NEAR(r->at(r->horizon()).value, 1.0, 2e-5);  // settled within settled_fraction
}

TEST(ModalStepResponse, RepeatedAndClusteredPolesAreLeftToTheExactHoldPath) {
  EXPECT_FALSE(modal_of(TransferFunction::all_pole(Polynomial::from_roots({-1.0, -1.0, -1.0}))).has_value());
  // Poles 1e-6 apart: residues ~1e6 that cancel.
  EXPECT_FALSE(modal_of(TransferFunction::all_pole(Polynomial::from_roots({-1.0, -1.0 - 1e-6, -3.0}))).has_value());
  EXPECT_TRUE(modal_of(TransferFunction::all_pole(Polynomial::from_roots({-1.0, -2.0, -3.0}))).has_value());
}

// A response that returns to zero (G(0) = 0): s / ((s + 1)(s + 2)) steps to
// e^{-t} - e^{-2t}, peak 1/4 at ln 2; its tolerances are relative to the peak, so a
// response whose modes cancel to 1e-7 of their size is refused.
TEST(ModalStepResponse, ZeroDcGainIsMeasuredAgainstItsPeak) {
  const auto r = modal_of(tf_of({1.0, 0.0}, {1.0, 3.0, 2.0}));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->final_value(), 0.0);
  for (int k = 0; k < r->samples(); ++k) {
    const double t = r->times()[k];
    ASSERT_NEAR(r->values()[k], std::exp(-t) - std::exp(-2.0 * t), 1e-15) << "t = " << t;
  }
  const StepMetrics m = step_metrics(*r, 0.0);
  EXPECT_NEAR(m.peak, 0.25, 1e-15);
  EXPECT_NEAR(m.peak_time, std::log(2.0), 1e-9);
  EXPECT_LE(std::abs(r->at(r->horizon()).value), 1e-9 * 2.0);  // the tail below 1e-9 of sum |r_i| = 2
  // s / ((s + 1)(s + 1 + 1e-7)(s + 3)): residues ~5e6 at the two close poles cancel to a
  // response of peak ~0.1.
  const Polynomial den = Polynomial::from_roots({-1.0, -1.0 - 1e-7, -3.0});
  EXPECT_FALSE(modal_of(TransferFunction(Polynomial{0.0, 1.0}, den)).has_value());
  EXPECT_FALSE(modal_of(TransferFunction(Polynomial{0.0}, den)).has_value());  // G = 0
}

TEST(ModalStepResponse, RejectsUnstableAndImproperSystems) {
  EXPECT_THROW(modal_of(tf_of({1.0}, {1.0, -1.0, 2.0})), InputError);
  EXPECT_THROW(ModalStepResponse::simulate(tf_of({1.0, 0.0, 0.0}, {1.0, 1.0}), std::vector<Cplx>{-1.0}),
               InputError);
}

TEST(ModalStepResponse, FixedHorizonIsHonoured) {
  StepResponseOptions options;
  options.horizon = 3.25;
  const auto r = ModalStepResponse::simulate(tf_of({1.0}, {1.0, 1.0}), std::vector<Cplx>{-1.0}, options);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->horizon(), 3.25);
  EXPECT_NEAR(r->values().back(), 1.0 - std::exp(-3.25), 1e-14);
}

// The case behind this path: k-scaling by ratios spreads the poles of Butterworth-6 from
// one decade (k = 1) to 752 / 0.32 rad/s (k = 3). The grid must not grow with the spread.
TEST(ModalStepResponse, SampleCountDoesNotGrowWithPoleSpread) {
  const Polynomial base = transient_base_polynomial("butterworth6");
  const auto samples_at = [&](double k) {
    const auto r = modal_of(TransferFunction::all_pole(scale_ratios(base, k)));
    EXPECT_TRUE(r.has_value()) << "k = " << k;
    return r ? r->samples() : 0;
  };
  const int at_one = samples_at(1.0);
  for (double k : {1.5, 2.0, 2.5, 3.0}) EXPECT_LT(samples_at(k), 4 * at_one) << "k = " << k;
  EXPECT_LT(at_one, 400);
}

// Metrics of the modal path against the exact zero-order-hold path (a different
// computation: balanced state space, matrix exponential) and the dense reference.
void expect_same_metrics(const StepMetrics& a, const StepMetrics& b, double time_tolerance) {
  EXPECT_NEAR(a.overshoot_pct, b.overshoot_pct, 1e-6);
  EXPECT_NEAR(a.undershoot_pct, b.undershoot_pct, 1e-6);
  EXPECT_NEAR(a.rise_time, b.rise_time, time_tolerance * b.rise_time);
  EXPECT_NEAR(a.settling_time, b.settling_time, time_tolerance * b.settling_time);
  EXPECT_NEAR(a.transient_time, b.transient_time, time_tolerance * b.transient_time);
  // An overshoot of 1e-7 % or so peaks late, where the hold path's horizon (extended to a
  // 2e-5 band) may cut it short while the modal one (1e-9 bound) does not: compare peaks
  // only where they are metrics a user reads.
  if (b.overshoot_pct > 1e-3) {
    EXPECT_NEAR(a.peak_time, b.peak_time, time_tolerance * b.peak_time);
    EXPECT_NEAR(a.peak, b.peak, 1e-9 * b.peak);
  }
}

TEST(ModalStepResponse, RatioScaledButterworthMatchesTheHoldPathAndTheDenseReference) {
  const Polynomial base = transient_base_polynomial("butterworth6");
  for (double k : {1.0, 1.2, 1.204, 1.2421121056, 1.25, 1.5, 2.0, 2.5, 3.0}) {
    SCOPED_TRACE(::testing::Message() << "k = " << k);
    const TransferFunction tf = TransferFunction::all_pole(scale_ratios(base, k));
    TransientAnalysisOptions hold;
    hold.method = StepMethod::kZeroOrderHold;
    const TransientAnalysis fast = analyze_transient(tf);
    const TransientAnalysis exact = analyze_transient(tf, hold);
    EXPECT_EQ(exact.path, StepPath::kZeroOrderHold);
    expect_same_metrics(fast.step, exact.step, 1e-9);

    std::vector<double> num{tf.numerator().coefficient(0) / tf.denominator().leading_coefficient()};
    const testing::ReferenceStep reference(num, tf.poles());
    const testing::ReferenceInfo r = testing::reference_stepinfo(reference, reference.dc, 60.0, 2000000);
    EXPECT_NEAR(fast.step.overshoot_pct, r.overshoot_pct, 0.01);
    EXPECT_NEAR(fast.step.rise_time, r.rise_time, 1e-3 * r.rise_time);
    EXPECT_NEAR(fast.step.settling_time, r.settling_time, 1e-3 * r.settling_time);
  }
}

TEST(ModalStepResponse, AReusedWorkspaceGivesTheResultsOfAFreshOne) {
  // Long and short sample grids, more and fewer modes, a clustered case the hold path
  // takes (its storage dropped), one after the other: the arrays handed from analysis to
  // analysis hold longer stale samples and mode slots that must not show.
  const Polynomial base = transient_base_polynomial("butterworth6");
  std::vector<TransferFunction> systems;
  for (double k : {3.0, 1.0, 2.5, 1.2}) systems.push_back(TransferFunction::all_pole(scale_ratios(base, k)));
  systems.push_back(tf_of({1.0}, {1.0, 2.0, 1.0}));              // repeated pole: hold path
  systems.push_back(tf_of({2.0, 1.0}, {1.0, 0.4, 1.0}));         // a zero, one complex pair
  systems.push_back(tf_of({1.0}, {1.0, 1.0}));                   // one real mode
  systems.push_back(TransferFunction::all_pole(scale_ratios(base, 3.0)));
  ModalStepResponse::Storage storage;
  TransientAnalysisWorkspace workspace;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    SCOPED_TRACE(::testing::Message() << "system " << i);
    // The samples themselves, bit for bit.
    const auto fresh_response = modal_of(systems[i]);
    auto reused_response = ModalStepResponse::simulate(systems[i], systems[i].poles(), {}, storage);
    ASSERT_EQ(reused_response.has_value(), fresh_response.has_value());
    if (fresh_response) {
      const auto equal = [](std::span<const double> x, std::span<const double> y) {
        return std::equal(x.begin(), x.end(), y.begin(), y.end());
      };
      EXPECT_TRUE(equal(reused_response->times(), fresh_response->times()));
      EXPECT_TRUE(equal(reused_response->values(), fresh_response->values()));
      EXPECT_TRUE(equal(reused_response->slopes(), fresh_response->slopes()));
      storage = std::move(*reused_response).release_storage();
      EXPECT_EQ(reused_response->samples(), 0);  // a released response is empty
    }
    // And the analysis through a workspace.
    const TransientAnalysis fresh = analyze_transient(systems[i], systems[i].poles());
    const TransientAnalysis reused = analyze_transient(systems[i], systems[i].poles(), {}, workspace);
    EXPECT_EQ(reused.path, fresh.path);
    EXPECT_EQ(reused.samples, fresh.samples);
    const StepMetrics &a = reused.step, &b = fresh.step;
    for (auto [x, y] : {std::pair{a.rise_time, b.rise_time}, {a.settling_time, b.settling_time},
                        {a.transient_time, b.transient_time}, {a.settling_min, b.settling_min},
                        {a.settling_max, b.settling_max}, {a.overshoot_pct, b.overshoot_pct},
                        {a.undershoot_pct, b.undershoot_pct}, {a.peak, b.peak}, {a.peak_time, b.peak_time}}) {
      EXPECT_EQ(x, y);
    }
  }
}

// Ratio-scaled bases (k = 1 ... 3) and `random_count` random systems: poles over four
// decades, damping down to 0.01, zeros on either side (a third each).
std::vector<TransferFunction> grid_test_systems(unsigned seed, int random_count) {
  std::vector<TransferFunction> systems;
  for (const char* base : {"butterworth6", "chebyshev7", "ex1_4th", "arbitrary5"}) {
    for (int i = 0; i <= 200; ++i) {
      systems.push_back(TransferFunction::all_pole(scale_ratios(transient_base_polynomial(base), 1.0 + i / 100.0)));
    }
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < random_count; ++i) {
    const int order = 1 + i % 10;
    const std::vector<Cplx> poles =
        random_poles(rng, order, -1.5, 4.0, [&] { return std::pow(10.0, -2.0 * unit(rng)); });
    const Polynomial den = Polynomial::from_roots(poles);
    const double a0 = den.coefficient(0), z = std::pow(10.0, 3.0 * unit(rng) - 1.5);
    std::vector<double> num{a0};  // highest first
    if (i % 3 == 1) num = {a0 / z, a0};
    if (i % 3 == 2) num = {-a0 / z, a0};
    systems.emplace_back(Polynomial::from_highest_first(num), den);
  }
  return systems;
}

// The metrics of two grids for each system, to 1e-9 (relative, or percentage points).
// Returns how many systems took the modal path, and the samples each grid took on the
// first `counted` systems.
// The poles of tf, or none where one is unstable.
std::optional<std::vector<Cplx>> stable_poles_of(const TransferFunction& tf) {
  try {
    std::vector<Cplx> poles = tf.poles();
    require_stable_poles(poles);
    return poles;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

struct GridComparison {
  int compared = 0;
  long samples_a = 0, samples_b = 0;
};
GridComparison compare_grids(const std::vector<TransferFunction>& systems, const StepResponseOptions& options_a,
                             const StepResponseOptions& options_b, std::size_t counted) {
  GridComparison out;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const TransferFunction& tf = systems[i];
    const std::optional<std::vector<Cplx>> stable = stable_poles_of(tf);
    if (!stable) continue;  // a ratio scaling past the stable range
    const std::vector<Cplx>& poles = *stable;
    const auto a = ModalStepResponse::simulate(tf, poles, options_a);
    const auto b = ModalStepResponse::simulate(tf, poles, options_b);
    EXPECT_EQ(a.has_value(), b.has_value());
    if (!a || !b) continue;
    ++out.compared;
    if (i < counted) {
      out.samples_a += a->samples();
      out.samples_b += b->samples();
    }
    SCOPED_TRACE(::testing::Message() << "system " << i << ": " << a->samples() << " and " << b->samples()
                                      << " samples");
    const StepMetrics x = step_metrics(*a, a->final_value()), y = step_metrics(*b, b->final_value());
    const auto near = [](double u, double v) {
      return u == v || std::abs(u - v) <= 1e-9 * std::max(std::abs(v), 1e-300);  // u == v: both infinite
    };
    EXPECT_TRUE(near(x.rise_time, y.rise_time)) << x.rise_time << " " << y.rise_time;
    EXPECT_TRUE(near(x.settling_time, y.settling_time)) << x.settling_time << " " << y.settling_time;
    EXPECT_TRUE(near(x.transient_time, y.transient_time)) << x.transient_time << " " << y.transient_time;
    EXPECT_TRUE(near(x.settling_min, y.settling_min)) << x.settling_min << " " << y.settling_min;
    EXPECT_TRUE(near(x.settling_max, y.settling_max)) << x.settling_max << " " << y.settling_max;
    EXPECT_TRUE(near(x.peak, y.peak)) << x.peak << " " << y.peak;
    EXPECT_TRUE(near(x.peak_time, y.peak_time)) << x.peak_time << " " << y.peak_time;
    EXPECT_NEAR(x.overshoot_pct, y.overshoot_pct, 1e-9);
    EXPECT_NEAR(x.undershoot_pct, y.undershoot_pct, 1e-9);
  }
  return out;
}

TEST(ModalStepResponse, TheGridFloorMovesNoMetric) {
  // The live modes' step is what makes every crossing and extremum visible; the floor of
  // samples per horizon bounds the step only once a single real mode (monotone) or none
  // is alive, which a floor of 2 stretches to half the horizon. Metrics with floors of
  // 2 and 128 (the zero-order-hold path's) agree to rounding on ratio-scaled bases and on
  // random systems: poles over four decades, damping down to 0.01, zeros on either side.
  StepResponseOptions sparse, dense;
  sparse.modal_min_samples = 2;
  dense.modal_min_samples = 128;
  EXPECT_GT(compare_grids(grid_test_systems(20261215, 2000), sparse, dense, 0).compared, 2000);
}

TEST(ModalStepResponse, TheGradedStepMovesNoMetric) {
  // A real mode's step limit doubles for each fall of its amplitude by 16 below 1e-4
  // |G(0)|; without grading every live mode keeps resolution / |p| until it is inactive.
  // The metrics agree on the ratio-scaled bases (all-real poles from k ~ 1.25 on) and on
  // random systems, and the graded grid takes far fewer samples on the bases.
  StepResponseOptions ungraded;
  ungraded.modal_graded_amplitude = 0.0;
  const GridComparison c = compare_grids(grid_test_systems(20261216, 1500), StepResponseOptions{}, ungraded, 4 * 201);
  EXPECT_GT(c.compared, 1800);
  EXPECT_LT(static_cast<double>(c.samples_a), 0.8 * static_cast<double>(c.samples_b));
}

// stop_once_peak_is_bounded ends the grid where |G(0)| + sum |v_i z_i| falls below the
// largest sample: the peak, max |y|, and its time are bit for bit those of the full
// horizon and of the full metrics (an overshoot smaller than a deep undershoot may come later), on the test systems and on versions of them that return to zero (a zero at
// s = 0 instead of the DC gain), with far fewer samples.
TEST(ModalStepResponse, StoppingOnceThePeakIsBoundedKeepsThePeak) {
  std::vector<TransferFunction> systems = grid_test_systems(20261222, 1500);
  const std::size_t count = systems.size();
  for (std::size_t i = 0; i < count; i += 2) {
    systems.emplace_back(Polynomial{0.0, systems[i].numerator().coefficient(0)}, systems[i].denominator());
  }
  StepResponseOptions stop;
  stop.stop_once_peak_is_bounded = true;
  StepMetricsOptions peak_only;
  peak_only.peak_only = true;
  int compared = 0, zero_gain = 0;
  long samples_full = 0, samples_stopped = 0;
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const TransferFunction& tf = systems[i];
    const std::optional<std::vector<Cplx>> stable = stable_poles_of(tf);
    if (!stable) continue;  // a ratio scaling past the stable range
    const std::vector<Cplx>& poles = *stable;
    const auto full = ModalStepResponse::simulate(tf, poles);
    const auto stopped = ModalStepResponse::simulate(tf, poles, stop);
    ASSERT_EQ(full.has_value(), stopped.has_value()) << "system " << i;
    if (!full) continue;
    ++compared;
    zero_gain += full->final_value() == 0.0 ? 1 : 0;
    samples_full += full->samples();
    samples_stopped += stopped->samples();
    const StepMetrics a = step_metrics(*full, full->final_value(), peak_only);
    const StepMetrics b = step_metrics(*stopped, stopped->final_value(), peak_only);
    EXPECT_EQ(a.peak, b.peak) << "system " << i;
    EXPECT_EQ(a.peak_time, b.peak_time) << "system " << i;
    // peak_only (for G(0) = 0 SignalTrack::largest_magnitude, which solves the smaller
    // sense only where it might win) gives the full metrics' peak.
    const StepMetrics all = step_metrics(*full, full->final_value());
    EXPECT_EQ(a.peak, all.peak) << "system " << i;
    EXPECT_EQ(a.peak_time, all.peak_time) << "system " << i;
  }
  EXPECT_GT(compared, 2500);
  EXPECT_GT(zero_gain, 500);
  EXPECT_LT(static_cast<double>(samples_stopped), 0.6 * static_cast<double>(samples_full));
  std::printf("%d systems (%d returning to zero): %ld samples stopped, %ld full\n", compared, zero_gain, samples_stopped,
              samples_full);
}

TEST(ModalStepResponse, NearlyLevelTurningPointsAreAllSolved) {
  // Two systems (from a 46,000-system comparison) whose highest (lowest) turning point is
  // not the one with the best cubic Hermite estimate between samples: solving only that
  // one gave overshoot 6.492 % instead of 6.505 % and undershoot 192.743 % instead of
  // 192.767 %, both beyond the 0.01-point tolerance. Held to the dense reference.
  struct Case {
    std::vector<double> num, den;  // highest power first
  };
  const Case cases[] = {
      {{-662368.68866987177, 59281.662628208054}, {1.0, 5.7940924274700567, 30062.280631251979, 59281.662628208054}},
      {{3.5381805690090897e-07, 2.3522545953281508e-06},
       {1.0, 0.01047121376951462, 0.003083688718799596, 1.6333106724634184e-05, 2.3522545953281508e-06}},
  };
  for (const Case& c : cases) {
    const TransferFunction tf = tf_of(c.num, c.den);
    const std::vector<Cplx> poles = tf.poles();
    const auto response = ModalStepResponse::simulate(tf, poles);
    ASSERT_TRUE(response.has_value());
    const StepMetrics m = step_metrics(*response, response->final_value());
    const testing::ReferenceStep reference(c.num, poles);
    const testing::ReferenceInfo r =
        testing::reference_stepinfo(reference, reference.dc, response->horizon(), 2000000);
    EXPECT_NEAR(m.overshoot_pct, r.overshoot_pct, 1e-3);
    EXPECT_NEAR(m.undershoot_pct, r.undershoot_pct, 1e-3);
    EXPECT_NEAR(m.peak_time, r.peak_time, 1e-3 * r.peak_time);
  }
}

TEST(ModalStepResponse, RandomSystemsMatchTheDenseReference) {
  // Poles over three decades, some lightly damped; a third with a left-half-plane zero, a
  // third with a right-half-plane zero (undershoot, dips before the first regular step).
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int modal = 0;
  for (int i = 0; i < 60; ++i) {
    const int order = 1 + i % 10;
    const std::vector<Cplx> poles = random_poles(rng, order, -1.0, 3.0, [&] { return 0.05 + 0.9 * unit(rng); });
    const Polynomial den = Polynomial::from_roots(poles);
    const double z = std::pow(10.0, 2.0 * unit(rng) - 0.5);
    const double a0 = den.coefficient(0);
    std::vector<double> num{a0};                      // highest first, den monic
    if (i % 3 == 1) num = {a0 / z, a0};
    if (i % 3 == 2) num = {-a0 / z, a0};
    SCOPED_TRACE(::testing::Message() << "case " << i << ", order " << order << ", zero " << z);
    const TransferFunction tf(Polynomial::from_highest_first(num), den);
    const auto response = ModalStepResponse::simulate(tf, tf.poles());
    if (!response) continue;
    ++modal;
    const StepMetrics m = step_metrics(*response, response->final_value());
    const testing::ReferenceStep reference(num, poles);
    const testing::ReferenceInfo r =
        testing::reference_stepinfo(reference, reference.dc, response->horizon(), 1000000);
    EXPECT_NEAR(m.overshoot_pct, r.overshoot_pct, 0.01);
    EXPECT_NEAR(m.undershoot_pct, r.undershoot_pct, 0.01);
    EXPECT_NEAR(m.rise_time, r.rise_time, 1e-3 * r.rise_time);
    EXPECT_NEAR(m.settling_time, r.settling_time, 1e-3 * r.settling_time);
    EXPECT_NEAR(m.transient_time, r.transient_time, 1e-3 * r.transient_time);
    if (r.overshoot_pct > 1e-3) {
      EXPECT_NEAR(m.peak, r.peak, 1e-6 * r.peak);
      EXPECT_NEAR(m.peak_time, r.peak_time, 1e-3 * r.peak_time);
    }
    EXPECT_NEAR(m.settling_min, r.settling_min, 1e-6 * std::abs(reference.dc));
    EXPECT_NEAR(m.settling_max, r.settling_max, 1e-6 * std::abs(reference.dc));
  }
  EXPECT_GT(modal, 50);  // distinct random poles: the fast path serves nearly all
}

TEST(ModalStepResponse, TheoremOneIsAnExactTimeScaling) {
  // P(s) -> k^n P(s/k): every time metric divides by k, amplitudes are unchanged.
  const Polynomial base = transient_base_polynomial("chebyshev7");
  const TransientAnalysis one = analyze_transient(TransferFunction::all_pole(base));
  for (double k : {0.1, 3.0, 40.0}) {
    const TransientAnalysis scaled = analyze_transient(TransferFunction::all_pole(scale_pulsatances(base, k)));
    ASSERT_EQ(scaled.path, StepPath::kModal);
    EXPECT_NEAR(scaled.step.overshoot_pct, one.step.overshoot_pct, 1e-8);
    EXPECT_NEAR(scaled.step.rise_time * k, one.step.rise_time, 1e-9 * one.step.rise_time);
    EXPECT_NEAR(scaled.step.settling_time * k, one.step.settling_time, 1e-9 * one.step.settling_time);
    EXPECT_NEAR(scaled.step.peak_time * k, one.step.peak_time, 1e-9 * one.step.peak_time);
  }
}

}  // namespace
}  // namespace ctrlsweep
