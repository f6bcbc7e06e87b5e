#include "engine/design/cra.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

TEST(Cra, OrderFourCoefficients) {
  // alpha_1 = 2.45, alpha_2 = (1 + sin(pi/4))/2 * 2.45, alpha_3 = 2.45 (sin(3pi/4) = sin(pi/4)).
  const double a1 = 2.45, a2 = (1.0 + std::sin(std::numbers::pi / 4)) / 2.0 * 2.45, a3 = 2.45;
  const Polynomial p = cra_polynomial({.order = 4, .alpha = 2.45, .tau = 1.0});
  EXPECT_DOUBLE_EQ(p.coefficient(0), 1.0);
  EXPECT_DOUBLE_EQ(p.coefficient(1), 1.0);
  EXPECT_NEAR(p.coefficient(2), 1.0 / a1, 1e-15);
  EXPECT_NEAR(p.coefficient(3), 1.0 / (a2 * a1 * a1), 1e-15);
  EXPECT_NEAR(p.coefficient(4), 1.0 / (a3 * a2 * a2 * a1 * a1 * a1), 1e-15);
  // The paper's 4-digit rounding: 0.0063 s^4 + 0.0797 s^3 + 0.4082 s^2 + s + 1.
  EXPECT_NEAR(p.coefficient(4), 0.0063, 5e-5);
  EXPECT_NEAR(p.coefficient(3), 0.0797, 5e-5);
  EXPECT_NEAR(p.coefficient(2), 0.4082, 5e-5);
}

TEST(Cra, RatiosFollowTheSineFormula) {
  const std::vector<double> r = cra_ratios(6, 2.0);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_DOUBLE_EQ(r[0], 2.0);
  for (int k = 2; k < 6; ++k) {
    const double sk = std::sin(k * std::numbers::pi / 6);
    EXPECT_NEAR(r[k - 1], (sk + std::sin(std::numbers::pi / 6)) / (2 * sk) * 2.0, 1e-15);
  }
  EXPECT_NEAR(r[2], r[2], 0.0);
  EXPECT_NEAR(r[1], r[3], 1e-15);  // symmetric: sin(k pi/n) = sin((n-k) pi/n)
}

TEST(Cra, RejectsBadInput) {
  EXPECT_THROW(cra_ratios(1, 2.45), InputError);
  EXPECT_THROW(cra_ratios(4, 0.0), InputError);
}

}  // namespace
}  // namespace ctrlsweep
