#include "engine/numerics/real_roots.hpp"

#include <cmath>
#include <complex>
#include <string>
#include <vector>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

// The span form's roots in (lo, hi) with the crossing direction asked for (degree <= 16).
std::vector<double> found(const Polynomial& p, double lo, double hi, int crossing) {
  std::vector<double> scratch(real_roots_scratch_size(16)), roots(16);
  RealRootsOptions options;
  options.crossing = crossing;
  const std::size_t n = real_roots_in(std::span(p.coefficients()), lo, hi, scratch, roots, options);
  return std::vector<double>(roots.begin(), roots.begin() + static_cast<std::ptrdiff_t>(n));
}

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

// Real roots 1.3x to 10x apart over four decades beside complex pairs, degrees up to 16:
// every root found, to full precision, whatever model of the pieces Newton starts from
// (the roots of the derivatives are only breaks; the roots asked for are polished to the
// last bits).
TEST(RealRoots, RandomPolynomialsGiveEveryRealRootToFullPrecision) {
  std::mt19937 generator(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<double> expected;
    double x = std::pow(10.0, -2.0 + unit(generator));
    const int real_count = 1 + trial % 8;
    for (int i = 0; i < real_count; ++i) {
      expected.push_back(x);
      x *= 1.3 + 8.7 * unit(generator);
    }
    std::vector<std::complex<double>> roots(expected.begin(), expected.end());
    for (int i = 0; i < trial % 5; ++i) {
      const std::complex<double> z = std::polar(std::pow(10.0, -2.0 + 4.0 * unit(generator)), 0.3 + 2.5 * unit(generator));
      roots.push_back(z);
      roots.push_back(std::conj(z));
    }
    if (trial % 3 == 0) roots.emplace_back(-std::pow(10.0, -1.0 + 2.0 * unit(generator)), 0.0);
    const Polynomial p = Polynomial::from_roots(roots) * (trial % 2 == 0 ? 3.5 : -0.25);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", degree " + std::to_string(p.degree()));
    const std::vector<double> found = real_roots_in(p, 0.0, root_magnitude_bound(p));
    ASSERT_EQ(found.size(), expected.size());
    for (std::size_t i = 0; i < found.size(); ++i) {
      // The condition of a simple root: |p(x)| within rounding moves it by ~eps sum|a_i x^i| / |x p'(x)|.
      const double xi = found[i];
      double terms = 0.0, power = 1.0;
      for (int k = 0; k <= p.degree(); ++k, power *= xi) terms += std::abs(p.coefficient(k)) * power;
      const double condition = terms / std::abs(xi * p.derivative()(xi));
      EXPECT_NEAR(xi, expected[i], 8.0 * std::numeric_limits<double>::epsilon() * condition * expected[i] + 1e-15 * expected[i])
          << "root " << i;
    }
  }
}

// A factor x^k: the other roots as for the deflated polynomial, 0 once where the interval
// holds it.
TEST(RealRoots, RootsAtZeroAreDeflatedExactly) {
  for (int k = 1; k <= 7; ++k) {
    std::vector<std::complex<double>> roots(static_cast<std::size_t>(k), 0.0);
    for (const double r : {-3.0, 0.5, 2.0}) roots.emplace_back(r, 0.0);
    roots.emplace_back(1.0, 1.0);
    roots.emplace_back(1.0, -1.0);
    const Polynomial p = Polynomial::from_roots(roots);
    const std::vector<double> positive = real_roots_in(p, 0.0, 10.0);
    ASSERT_EQ(positive.size(), 2u) << "k = " << k;
    EXPECT_NEAR(positive[0], 0.5, 1e-15);
    EXPECT_NEAR(positive[1], 2.0, 1e-15);
    const std::vector<double> all = real_roots_in(p, -10.0, 10.0);
    ASSERT_EQ(all.size(), 4u) << "k = " << k;
    EXPECT_NEAR(all[0], -3.0, 1e-14);
    EXPECT_EQ(all[1], 0.0);
    EXPECT_NEAR(all[2], 0.5, 1e-15);
    EXPECT_NEAR(all[3], 2.0, 1e-15);
  }
  EXPECT_EQ(real_roots_in(Polynomial{0.0, 0.0, 3.0}, -1.0, 1.0), std::vector<double>{0.0});
  EXPECT_TRUE(real_roots_in(Polynomial{0.0, 0.0, 3.0}, 0.0, 1.0).empty());
}

// RealRootsOptions::crossing keeps the roots where p rises (or falls) through 0, also
// below 0 behind a factor x^k of odd k (which flips the sign there), and exact zeros.
TEST(RealRoots, CrossingDirectionSelectsRisingOrFallingRoots) {
  // (x - 1)(x - 2)(x - 3)(x - 4): + at 0; falls at 1 and 3, rises at 2 and 4 (each root
  // conditioned to ~100 eps).
  const Polynomial p = Polynomial::from_roots({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(found(p, 0.0, 10.0, -1).size(), 2u);
  EXPECT_NEAR(found(p, 0.0, 10.0, -1)[0], 1.0, 1e-13);
  EXPECT_NEAR(found(p, 0.0, 10.0, -1)[1], 3.0, 1e-13);
  EXPECT_NEAR(found(p, 0.0, 10.0, +1)[0], 2.0, 1e-13);
  EXPECT_NEAR(found(p, 0.0, 10.0, +1)[1], 4.0, 1e-13);
  EXPECT_EQ(found(p, 0.0, 10.0, 0).size(), 4u);
  // x^3 (x + 2)(x - 1): rises through -2, falls through 0 (x^3 times -2), rises through 1.
  const Polynomial q = Polynomial::from_roots({0.0, 0.0, 0.0, -2.0, 1.0});
  const std::vector<double> rising = found(q, -10.0, 10.0, +1), falling = found(q, -10.0, 10.0, -1);
  ASSERT_EQ(rising.size(), 2u);
  EXPECT_NEAR(rising[0], -2.0, 1e-13);
  EXPECT_NEAR(rising[1], 1.0, 1e-13);
  EXPECT_EQ(falling, std::vector<double>{0.0});
  // x^2 (x - 1): 0 is touched, not crossed, and returned either way (an exact zero).
  EXPECT_EQ(found(Polynomial::from_roots({0.0, 0.0, 1.0}), -1.0, 0.5, +1), std::vector<double>{0.0});
  // A linear p: its slope is its root's direction (1 - x falls through 1, -x through 0).
  EXPECT_TRUE(found(Polynomial{1.0, -1.0}, 0.0, 2.0, +1).empty());
  EXPECT_EQ(found(Polynomial{1.0, -1.0}, 0.0, 2.0, -1).size(), 1u);
  EXPECT_TRUE(found(Polynomial{0.0, -1.0}, -1.0, 1.0, +1).empty());
  EXPECT_EQ(found(Polynomial{0.0, -1.0}, -1.0, 1.0, -1), std::vector<double>{0.0});
  // The reduced tolerance still lands within it of the root.
  RealRootsOptions coarse;
  coarse.tolerance = 1e-9;
  const Polynomial r = Polynomial::from_roots({0.7, 5.0, std::complex<double>(1.0, 2.0), std::complex<double>(1.0, -2.0)});
  std::vector<double> scratch(real_roots_scratch_size(4)), roots(4);
  const std::size_t n = real_roots_in(std::span(r.coefficients()), 0.0, 10.0, scratch, roots, coarse);
  ASSERT_EQ(n, 2u);
  EXPECT_NEAR(roots[0], 0.7, 1e-12);
  EXPECT_NEAR(roots[1], 5.0, 1e-11);
}

// A polynomial with no sign change in its coefficients has no positive root; with one it
// has exactly one (Descartes), found to full precision, inside the interval only where the
// polynomial changes sign across it.
TEST(RealRoots, OneOrNoSignChangeGivesTheSinglePositiveRoot) {
  // Negative real roots and a left-half-plane pair: every coefficient positive.
  const Polynomial none = Polynomial::from_roots({-1.0, -2.0, -30.0, std::complex<double>(-0.05, 2.2),
                                                  std::complex<double>(-0.05, -2.2)});
  EXPECT_TRUE(found(none, 0.0, 1e6, 0).empty());
  // One root at 3.7 beside those: p(0) < 0, rising through it.
  const Polynomial one = Polynomial::from_roots({3.7, -1.0, -2.0, -30.0, std::complex<double>(-0.05, 2.2),
                                                 std::complex<double>(-0.05, -2.2)});
  const std::vector<double> all = found(one, 0.0, root_magnitude_bound(one), 0);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_NEAR(all[0], 3.7, 4.0 * std::numeric_limits<double>::epsilon() * 3.7);
  EXPECT_EQ(found(one, 0.0, 100.0, +1).size(), 1u);
  EXPECT_TRUE(found(one, 0.0, 100.0, -1).empty());
  EXPECT_EQ(found(one * -1.0, 0.0, 100.0, -1).size(), 1u);  // -p falls through it
  EXPECT_TRUE(found(one, 4.0, 100.0, 0).empty());           // the root outside the interval
  // x^2 - x - 2 = (x - 2)(x + 1), exactly 0 at the end 2: the interval is open.
  EXPECT_TRUE(found(Polynomial{-2.0, -1.0, 1.0}, 0.5, 2.0, 0).empty());
  EXPECT_EQ(found(Polynomial{-2.0, -1.0, 1.0}, 0.5, 2.5, 0), std::vector<double>{2.0});
  EXPECT_EQ(found(one, 3.0, 4.0, 0).size(), 1u);
  // A root far below the others (and x^2 deflated first): still to full precision.
  const Polynomial small = Polynomial::from_roots({0.0, 0.0, 2e-7, -5.0, -9e3});
  const std::vector<double> tiny = found(small, 0.0, root_magnitude_bound(small), 0);
  ASSERT_EQ(tiny.size(), 1u);
  EXPECT_NEAR(tiny[0], 2e-7, 1e-15 * 2e-7 + 8.0 * std::numeric_limits<double>::epsilon() * 2e-7);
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

TEST(RealRoots, RootFarBelowTheBoundOfAHighDegreePolynomial) {
  // 1 - sum_{k=1}^{15} (1e6 x)^k / k! - x^16: monotone on x > 0, its root at
  // y = 1e6 x with e^y = 2 (the truncation is ~1e-16 there), the root bound ~1e77.
  // Newton from the far end shrinks x by ~1 - 1/16 per step; bisection has to take over.
  std::vector<double> c(17);
  c[0] = 1.0;
  double term = 1.0;
  for (int k = 1; k <= 15; ++k) {
    term *= 1e6 / k;
    c[k] = -term;
  }
  c[16] = -1.0;
  const Polynomial p(c);
  const double bound = root_magnitude_bound(p);
  EXPECT_GT(bound, 1e70);
  const std::vector<double> found = real_roots_in(p, 0.0, bound);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0], std::log(2.0) / 1e6, 1e-12 * std::log(2.0) / 1e6);
}

TEST(RealRoots, BoundKeepsATermWhoseQuotientUnderflows) {
  // 1e10 x^2 - 1e-320: |a_0 / a_2| = 1e-330 underflows to 0 as a quotient, which dropped
  // the only term and gave a bound of DBL_MIN; the root is at 1e-165.
  const Polynomial p(std::vector<double>{-1e-320, 0.0, 1e10});
  const double bound = root_magnitude_bound(p);
  EXPECT_GT(bound, 1e-165);
  const std::vector<double> found = real_roots_in(p, 0.0, bound);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0], 1e-165, 1e-3 * 1e-165);  // a subnormal constant: 2 digits of it exact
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
    // Fujiwara's bound itself, by pow: the power-of-two form (from the coefficients' binary
    // exponents) lies between it and eight times it.
    const int n = p.degree();
    double fujiwara = 0.0;
    for (int i = 0; i < n; ++i) {
      const double ratio = std::abs(c[i] / c[n]) / (i == 0 ? 2.0 : 1.0);
      if (ratio > 0.0) fujiwara = std::max(fujiwara, 2.0 * std::pow(ratio, 1.0 / (n - i)));
    }
    EXPECT_GE(bound, fujiwara);
    EXPECT_LE(bound, 8.0 * fujiwara * (1 + 1e-12) + std::numeric_limits<double>::min());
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

TEST(RealRoots, RootInBracketFromAStartInsideOrOutside) {
  // (x - 0.3)(x - 2)(x - 7): the root 2 in [1, 4], from a start inside the bracket, at the
  // root itself, and outside it (then from the bracket's midpoint).
  const Polynomial p = Polynomial::from_roots({0.3, 2.0, 7.0});
  const std::vector<double> c = p.coefficients();
  const std::vector<double> dc = p.derivative().coefficients();
  for (const double start : {2.5, 1.1, 2.0, 9.0, -1.0}) {
    const double root = root_in_bracket(c, dc, 1.0, 4.0, p(1.0), start);
    EXPECT_NEAR(root, 2.0, 4.0 * std::numeric_limits<double>::epsilon() * 2.0) << "start " << start;
  }
  // From 0: Newton starts at |c0 / c1| (the smallest root's estimate), here inside.
  const double smallest = root_in_bracket(c, dc, 0.0, 1.0, p(0.0), std::numeric_limits<double>::quiet_NaN());
  EXPECT_NEAR(smallest, 0.3, 4.0 * std::numeric_limits<double>::epsilon() * 0.3);
}

}  // namespace
}  // namespace ctrlsweep
