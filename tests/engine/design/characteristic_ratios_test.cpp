#include "engine/design/characteristic_ratios.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

TEST(CharacteristicRatios, DefinitionsOnTheDominantPolePolynomial) {
  // s^4 + 21 s^3 + 130 s^2 + 218 s + 180: a = {180, 218, 130, 21, 1}.
  const CoefficientRatios r = coefficient_ratios(Polynomial::from_highest_first({1, 21, 130, 218, 180}));
  ASSERT_EQ(r.alpha.size(), 3u);
  EXPECT_DOUBLE_EQ(r.alpha[0], 218.0 * 218.0 / (180.0 * 130.0));
  EXPECT_DOUBLE_EQ(r.alpha[1], 130.0 * 130.0 / (218.0 * 21.0));
  EXPECT_DOUBLE_EQ(r.alpha[2], 21.0 * 21.0 / (130.0 * 1.0));
  ASSERT_EQ(r.beta.size(), 4u);
  EXPECT_DOUBLE_EQ(r.beta[0], 180.0 / 218.0);
  EXPECT_DOUBLE_EQ(r.beta[3], 21.0);
  EXPECT_DOUBLE_EQ(r.tau, 218.0 / 180.0);
  for (std::size_t i = 0; i < r.alpha.size(); ++i) {
    EXPECT_NEAR(r.alpha[i], r.beta[i + 1] / r.beta[i], 1e-12);  // alpha_i = beta_i / beta_{i-1}
  }
}

TEST(CharacteristicRatios, RebuildIsTheInverseMap) {
  const Polynomial p = Polynomial::from_highest_first({1.71, 2.97, 2.78, 2.05, 0.90, 0.21});
  const CoefficientRatios r = coefficient_ratios(p);
  const Polynomial q = polynomial_from_ratios(p.coefficient(0), r.tau, r.alpha);
  ASSERT_EQ(q.degree(), 5);
  for (int i = 0; i <= 5; ++i) EXPECT_NEAR(q.coefficient(i), p.coefficient(i), 1e-12);
  // Closed form a_i = a0 tau^i / prod_{j=1}^{i-1} alpha_{i-j}^j at i = 4.
  const double a4 = 0.21 * std::pow(r.tau, 4) /
                    (r.alpha[2] * std::pow(r.alpha[1], 2) * std::pow(r.alpha[0], 3));
  EXPECT_NEAR(q.coefficient(4), a4, 1e-12);
}

TEST(CharacteristicRatios, LipatovSokolovSufficientTests) {
  const LipatovSokolovTest cdm = lipatov_sokolov({2.5, 2.0, 2.0});
  EXPECT_TRUE(cdm.stability_condition_holds);  // 2.5*2 = 5, 2*2 = 4 >= 2.1479
  EXPECT_TRUE(cdm.stability_corollary_holds);
  EXPECT_FALSE(cdm.instability_condition_holds);
  EXPECT_DOUBLE_EQ(cdm.min_adjacent_product, 4.0);
  const LipatovSokolovTest weak = lipatov_sokolov({1.2, 0.8, 3.0});
  EXPECT_FALSE(weak.stability_condition_holds);
  EXPECT_TRUE(weak.instability_condition_holds);  // 1.2 * 0.8 = 0.96 <= 1
  // The corollary's constant is the real root of x^3 = x^2 + 1.
  const double x = kLipatovSokolovCorollaryRatio;
  EXPECT_NEAR(x * x * x - x * x - 1.0, 0.0, 1e-3);
}

TEST(CharacteristicRatios, RejectsNonPositiveCoefficients) {
  EXPECT_THROW(coefficient_ratios(Polynomial::from_highest_first({1, -2, 3})), InputError);
  EXPECT_THROW(polynomial_from_ratios(1.0, 0.0, {2.0}), InputError);
}

}  // namespace
}  // namespace ctrlsweep
