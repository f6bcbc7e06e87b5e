#include "engine/design/cdm.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

TEST(Cdm, StandardFormOrderFour) {
  const Polynomial p = cdm_polynomial({.order = 4, .tau = 1.0, .gamma = {}});
  const std::vector<double> expected{1, 10, 50, 125, 125};
  const std::vector<double> actual = p.highest_first();
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(actual[i], expected[i], 1e-10);
}

TEST(Cdm, StandardFormRootsMatchTheirClosedForm) {
  // s^4 + 10 s^3 + 50 s^2 + 125 s + 125 = prod_i ((s + 2.5)^2 + w_i^2) with
  // w^2 = 6.25 +- sqrt(31.25), so every root has real part -2.5 (paper: -2.5 +- 3.44j,
  // -2.5 +- 0.81j).
  const auto roots = cdm_polynomial({.order = 4, .tau = 1.0, .gamma = {}}).roots();
  std::vector<double> imag;
  for (const auto& r : roots) {
    EXPECT_NEAR(r.real(), -2.5, 1e-9);
    imag.push_back(std::abs(r.imag()));
  }
  std::sort(imag.begin(), imag.end());
  EXPECT_NEAR(imag[0], std::sqrt(6.25 - std::sqrt(31.25)), 1e-9);
  EXPECT_NEAR(imag[3], std::sqrt(6.25 + std::sqrt(31.25)), 1e-9);
  EXPECT_NEAR(imag[0], 0.81, 0.005);
  EXPECT_NEAR(imag[3], 3.44, 0.005);
}

TEST(Cdm, StabilityLimits) {
  const std::vector<double> limits = cdm_stability_limits({2.5, 2.0, 2.0});
  EXPECT_DOUBLE_EQ(limits[0], 0.5);        // 1/gamma_2 + 1/gamma_0 (= inf)
  EXPECT_DOUBLE_EQ(limits[1], 0.5 + 0.4);  // 1/gamma_3 + 1/gamma_1
  EXPECT_DOUBLE_EQ(limits[2], 0.5);        // 1/gamma_4 (= inf) + 1/gamma_2
}

TEST(Cdm, TauScalesTime) {
  // With tau = 2 every beta halves: a_i(tau) = a_i(1) tau^i before normalisation.
  const Polynomial p1 = cdm_polynomial({.order = 3, .tau = 1.0, .gamma = {}});
  const Polynomial p2 = cdm_polynomial({.order = 3, .tau = 2.0, .gamma = {}});
  for (int i = 0; i <= 3; ++i) EXPECT_NEAR(p2.coefficient(i), p1.coefficient(i) / std::pow(2.0, 3 - i), 1e-12);
}

TEST(Cdm, RejectsBadInput) {
  EXPECT_THROW(cdm_polynomial({.order = 1, .tau = 1.0, .gamma = {}}), InputError);
  EXPECT_THROW(cdm_polynomial({.order = 4, .tau = 1.0, .gamma = {2.5, 2.0}}), InputError);
  EXPECT_THROW(cdm_polynomial({.order = 4, .tau = -1.0, .gamma = {}}), InputError);
}

}  // namespace
}  // namespace ctrlsweep
