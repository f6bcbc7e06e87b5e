#include "engine/design/k_scaling.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/design/characteristic_ratios.hpp"
#include "engine/transient/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

// The four example polynomials of the CRA paper, highest power first.
const std::vector<std::vector<double>> kExamples = {
    {0.01154, 0.08877, 0.3593, 0.909, 1},
    {1, 3.8637, 7.4641, 9.1416, 7.4641, 3.8637, 1},
    {1, 1.6932, 3.1835, 3.1692, 2.7051, 1.4829, 0.5618, 0.1024},
    {1.71, 2.97, 2.78, 2.05, 0.90, 0.21},
};

TEST(KScaling, TheoremOneExponents) {
  const Polynomial p = Polynomial::from_highest_first({1.0, 2.0, 3.0, 4.0});
  const Polynomial q = scale_pulsatances(p, 2.0);
  EXPECT_EQ(q.highest_first(), (std::vector<double>{1.0, 4.0, 12.0, 32.0}));  // k^{n-i} a_i
}

class TheoremOne : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(TheoremOne, StepResponseIsExactlyTimeScaled) {
  // y_k(t) = y(k t): evaluate both exact responses at the same physical instants.
  const auto [index, k] = GetParam();
  const Polynomial p = Polynomial::from_highest_first(kExamples[index]);
  const Polynomial pk = scale_pulsatances(p, k);
  const StepResponse base = simulate_step(TransferFunction::all_pole(p));
  const StepResponse scaled = simulate_step(TransferFunction::all_pole(pk));
  const double horizon = std::min(base.horizon(), k * scaled.horizon());
  const LinearSignal y = base.output_signal(0), yk = scaled.output_signal(0);
  for (int i = 1; i <= 200; ++i) {
    const double t = horizon * i / 200.0;  // time of the base response
    EXPECT_NEAR(scaled.value_at(yk, t / k), base.value_at(y, t), 1e-9) << "t = " << t;
  }
  // Consequences: overshoot unchanged, times divided by k.
  const StepMetrics m = step_metrics(base), mk = step_metrics(scaled);
  EXPECT_NEAR(mk.overshoot_pct, m.overshoot_pct, 1e-7);
  EXPECT_NEAR(mk.rise_time * k, m.rise_time, 1e-8 * m.rise_time);
  EXPECT_NEAR(mk.settling_time * k, m.settling_time, 1e-8 * m.settling_time);
  // Ratios kept, pulsatances multiplied by k.
  const CoefficientRatios r = coefficient_ratios(p.monic()), rk = coefficient_ratios(pk);
  for (std::size_t i = 0; i < r.alpha.size(); ++i) EXPECT_NEAR(rk.alpha[i], r.alpha[i], 1e-12 * r.alpha[i]);
  for (std::size_t i = 0; i < r.beta.size(); ++i) EXPECT_NEAR(rk.beta[i], k * r.beta[i], 1e-12 * k * r.beta[i]);
}

INSTANTIATE_TEST_SUITE_P(Examples, TheoremOne,
                         ::testing::Combine(::testing::Values(0, 1, 2, 3),
                                            ::testing::Values(0.5, 1.1, 1.4, 3.0)));

class TheoremTwo : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(TheoremTwo, RatiosScaleByKAndTauIsKept) {
  const auto [index, k] = GetParam();
  const Polynomial p = Polynomial::from_highest_first(kExamples[index]);
  const Polynomial pk = scale_ratios(p, k);
  const CoefficientRatios r = coefficient_ratios(p), rk = coefficient_ratios(pk);
  ASSERT_EQ(rk.alpha.size(), r.alpha.size());
  for (std::size_t i = 0; i < r.alpha.size(); ++i) EXPECT_NEAR(rk.alpha[i], k * r.alpha[i], 1e-12 * k * r.alpha[i]);
  EXPECT_NEAR(rk.tau, r.tau, 1e-12 * r.tau);
  EXPECT_NEAR(rk.beta[0], r.beta[0], 1e-12 * r.beta[0]);
}

INSTANTIATE_TEST_SUITE_P(Examples, TheoremTwo,
                         ::testing::Combine(::testing::Values(0, 1, 2, 3),
                                            ::testing::Values(0.8, 1.1, 2.0, 3.0)));

TEST(KScaling, ProposedPendubotPolynomialAtKOnePointOne) {
  // s^4 + 9.66k^3 s^3 + 46.6578k^5 s^2 + 107.31294k^6 s + 107.31294k^6.
  const double k = 1.1;
  const Polynomial q =
      scale_ratios(Polynomial::from_highest_first({1, 9.66, 46.6578, 107.31294, 107.31294}), k);
  const std::vector<double> expected{1, 9.66 * std::pow(k, 3), 46.6578 * std::pow(k, 5),
                                     107.31294 * std::pow(k, 6), 107.31294 * std::pow(k, 6)};
  const std::vector<double> actual = q.highest_first();
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-12 * expected[i]);
}

TEST(KScaling, ParsesModesAndRejectsBadK) {
  EXPECT_EQ(parse_k_scaling("ratio"), KScaling::kRatio);
  EXPECT_EQ(parse_k_scaling("pulsatance"), KScaling::kPulsatance);
  EXPECT_THROW(parse_k_scaling("time"), InputError);
  EXPECT_THROW(scale_ratios(Polynomial{1.0, 1.0}, 0.0), InputError);
  EXPECT_THROW(scale_pulsatances(Polynomial{1.0, 1.0}, -2.0), InputError);
}

}  // namespace
}  // namespace ctrlsweep
