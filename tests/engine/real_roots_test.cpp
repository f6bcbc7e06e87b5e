#include "engine/real_roots.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/input_error.hpp"

namespace ctrlsweep {
namespace {

TEST(RealRoots, FindsRootsSpreadOverDecades) {
  const std::vector<double> expected{1e-4, 0.3, 2.0, 7e3};
  std::vector<std::complex<double>> roots(expected.begin(), expected.end());
  roots.emplace_back(-5.0, 0.0);
  roots.emplace_back(0.5, 2.0);  // a complex pair: no real root
  roots.emplace_back(0.5, -2.0);
  const Polynomial p = Polynomial::from_roots(roots);
  const std::vector<double> found = real_roots_in(p, 0.0, root_magnitude_bound(p));
  ASSERT_EQ(found.size(), expected.size());
  for (std::size_t i = 0; i < found.size(); ++i) EXPECT_NEAR(found[i], expected[i], 1e-12 * expected[i]);
}

TEST(RealRoots, HonoursTheOpenInterval) {
  const Polynomial p = Polynomial::from_roots({1.0, 2.0, 3.0});
  EXPECT_EQ(real_roots_in(p, 1.5, 2.5).size(), 1u);
  EXPECT_TRUE(real_roots_in(p, 3.5, 10.0).empty());
  EXPECT_TRUE(real_roots_in(Polynomial{4.0}, 0.0, 1.0).empty());
  EXPECT_THROW(real_roots_in(Polynomial{0.0}, 0.0, 1.0), InputError);
}

TEST(RealRoots, DoubleRootWithoutSignChangeIsReportedOnlyWhenExact) {
  // (x - 1)^2 (x - 4): the double root sits on a critical point where p is exactly 0.
  const Polynomial p = Polynomial::from_roots({1.0, 1.0, 4.0});
  const std::vector<double> found = real_roots_in(p, 0.0, 10.0);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0], 1.0, 1e-12);
  EXPECT_NEAR(found[1], 4.0, 1e-12);
}

TEST(RealRoots, BoundEnclosesEveryRoot) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> c(2 + trial % 9);
    for (double& v : c) v = normal(rng) * std::pow(10.0, 3.0 * normal(rng));
    const Polynomial p(c);
    const double bound = root_magnitude_bound(p);
    for (const auto& z : p.roots()) EXPECT_LT(std::abs(z), bound * (1 + 1e-9));
    // Every real root found in (-bound, bound) is a root, and none is missed.
    std::size_t real = 0;
    for (const auto& z : p.roots()) real += std::abs(z.imag()) <= 1e-9 * std::abs(z);
    const std::vector<double> found = real_roots_in(p, -bound, bound);
    EXPECT_EQ(found.size(), real);
    for (double x : found) {
      double scale = 0.0;
      for (std::size_t i = 0; i < c.size(); ++i) scale += std::abs(c[i]) * std::pow(std::abs(x), i);
      EXPECT_LE(std::abs(p(x)), 1e-10 * scale);
    }
  }
}

}  // namespace
}  // namespace ctrlsweep
