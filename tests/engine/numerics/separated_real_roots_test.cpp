#include "engine/numerics/separated_real_roots.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/Polynomials>

#include "engine/catalog/transient_scenario.hpp"
#include "engine/design/k_scaling.hpp"
#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

std::vector<C> separated(const Polynomial& p, bool& found) {
  std::vector<C> roots(static_cast<std::size_t>(p.degree()));
  found = separated_real_roots(p.coefficients(), roots);
  return roots;
}

// The real parts of Eigen's PolynomialSolver roots (an independent QR code), ascending.
std::vector<double> eigen_roots(const Polynomial& p) {
  Eigen::VectorXd c(p.degree() + 1);
  for (int i = 0; i <= p.degree(); ++i) c[i] = p.coefficient(i);
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(c);
  std::vector<double> out;
  for (Eigen::Index i = 0; i < solver.roots().size(); ++i) out.push_back(solver.roots()[i].real());
  std::sort(out.begin(), out.end());
  return out;
}

// p changes sign across each claimed root: checked by evaluation, not by any solver.
void expect_sign_change_at(const Polynomial& p, double root) {
  const double below = p(root * (1.0 - 1e-10)), above = p(root * (1.0 + 1e-10));
  EXPECT_LT(below * above, 0.0) << "no sign change of p at " << root;
}

TEST(SeparatedRealRoots, SolvesRandomSpreadRootsAsTheyWereGiven) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 3 + trial % 10;
    // Roots over up to eight decades, neighbours at least a factor 1.5 apart.
    std::vector<double> magnitudes{std::pow(10.0, -2.0 + 2.0 * unit(rng))};
    for (int i = 1; i < n; ++i) magnitudes.push_back(magnitudes.back() * (1.5 + 4.0 * unit(rng)));
    std::vector<C> given;
    for (const double m : magnitudes) given.emplace_back(-m, 0.0);
    const Polynomial p = Polynomial::from_roots(given);
    bool found = false;
    const std::vector<C> roots = separated(p, found);
    if (!found) continue;
    ++solved;
    const std::vector<double> reference = eigen_roots(p);
    for (int i = 0; i < n; ++i) {
      const double expected = -magnitudes[static_cast<std::size_t>(n - 1 - i)];  // ascending
      const double root = roots[static_cast<std::size_t>(i)].real();
      EXPECT_EQ(roots[static_cast<std::size_t>(i)].imag(), 0.0);
      EXPECT_NEAR(root, expected, 1e-9 * std::abs(expected)) << "trial " << trial << " root " << i;
      EXPECT_NEAR(root, reference[static_cast<std::size_t>(i)], 1e-8 * std::abs(expected));
      expect_sign_change_at(p, root);
    }
  }
  // With ratios of 1.5 and more, the squarings separate nearly all of them.
  EXPECT_GT(solved, 2700);
}

TEST(SeparatedRealRoots, RatioScaledButterworthFromKOf1Point6) {
  // All six poles are real from k ~ 1.25 on; the coefficients separate them from k ~ 1.3.
  const Polynomial& base = transient_base_polynomial("butterworth6");
  for (double k = 1.6; k <= 3.0; k += 0.05) {
    const Polynomial p = apply_k_scaling(base, k, KScaling::kRatio);
    bool found = false;
    const std::vector<C> roots = separated(p, found);
    ASSERT_TRUE(found) << "k = " << k;
    const std::vector<double> reference = eigen_roots(p);
    for (std::size_t i = 0; i < roots.size(); ++i) {
      EXPECT_NEAR(roots[i].real(), reference[i], 1e-12 * std::abs(reference[i])) << "k = " << k;
      expect_sign_change_at(p, roots[i].real());
    }
  }
}

TEST(SeparatedRealRoots, ClaimsNothingItCannotProve) {
  bool found = true;
  // A complex pair (k = 1: the Butterworth poles themselves).
  separated(transient_base_polynomial("butterworth6"), found);
  EXPECT_FALSE(found);
  // A double root: no sign change around it.
  separated(Polynomial::from_roots({C(-1.0), C(-1.0), C(-5.0), C(-40.0)}), found);
  EXPECT_FALSE(found);
  // Roots 1e-7 apart: q between them is below its rounding bound, no sign is certain.
  separated(Polynomial::from_roots({C(-1.0), C(-1.0000001), C(-5.0), C(-40.0)}), found);
  EXPECT_FALSE(found);
  // A positive root (a change of sign in the coefficients), a zero coefficient.
  separated(Polynomial::from_roots({C(1.0), C(-3.0), C(-20.0)}), found);
  EXPECT_FALSE(found);
  separated(Polynomial{1.0, 0.0, 3.0, 1.0}, found);
  EXPECT_FALSE(found);
  // Degree 2 (closed form elsewhere), or beyond the fixed capacity.
  separated(Polynomial::from_roots({C(-1.0), C(-10.0)}), found);
  EXPECT_FALSE(found);
  std::vector<C> many;
  for (int i = 0; i <= kSeparatedRootsMaxDegree; ++i) many.emplace_back(-std::pow(3.0, i), 0.0);
  separated(Polynomial::from_roots(many), found);
  EXPECT_FALSE(found);
  // A non-finite coefficient.
  separated(Polynomial{1.0, INFINITY, 3.0, 1.0}, found);
  EXPECT_FALSE(found);
}

TEST(SeparatedRealRoots, TwoSquaringsSeparateRootsOnePercentApart) {
  // Squared twice the ratio 1.01 is only 1.04, but the break points between the
  // estimates still fall between the roots, where q's sign is far above its rounding:
  // a proof, and the roots follow to the conditioning of the pair (~1e-14 / 0.01).
  const Polynomial p = Polynomial::from_roots({C(-1.0), C(-1.01), C(-5.0), C(-40.0)});
  bool found = false;
  const std::vector<C> roots = separated(p, found);
  ASSERT_TRUE(found);
  const std::vector<double> expected{-40.0, -5.0, -1.01, -1.0};
  for (std::size_t i = 0; i < roots.size(); ++i) {
    EXPECT_NEAR(roots[i].real(), expected[i], 1e-11);
    expect_sign_change_at(p, roots[i].real());
  }
}

TEST(SeparatedRealRoots, NegativeCoefficientsHaveTheSameRoots) {
  const Polynomial p = Polynomial::from_roots({C(-0.5), C(-4.0), C(-30.0), C(-250.0), C(-2000.0)});
  bool found = false;
  const std::vector<C> positive = separated(p, found);
  ASSERT_TRUE(found);
  const std::vector<C> negative = separated(p * -1.0, found);
  ASSERT_TRUE(found);
  for (std::size_t i = 0; i < positive.size(); ++i) EXPECT_EQ(positive[i], negative[i]);
}

TEST(SeparatedRealRoots, WhereTheSquaringOverflowsTheCoefficientsThemselvesServe) {
  // Roots 1e50 ... 1e53: coefficients up to ~1e206, whose squares overflow; the quotients
  // of p itself (ratio 10 between neighbours) still bracket every root.
  const std::vector<double> magnitudes{1e50, 1e51, 1e52, 1e53};
  std::vector<C> given;
  for (const double m : magnitudes) given.emplace_back(-m, 0.0);
  const Polynomial p = Polynomial::from_roots(given);
  ASSERT_FALSE(std::isfinite(p.coefficient(0) * p.coefficient(0)));
  bool found = false;
  const std::vector<C> roots = separated(p, found);
  ASSERT_TRUE(found);
  for (std::size_t i = 0; i < roots.size(); ++i) {
    const double expected = -magnitudes[magnitudes.size() - 1 - i];
    EXPECT_NEAR(roots[i].real(), expected, 1e-12 * std::abs(expected));
  }
}

TEST(SeparatedRealRoots, SubnormalCoefficientsAreDeclined) {
  // Horner's rounding bound does not cover underflow: no claim on such coefficients.
  bool found = true;
  separated(Polynomial{4e-320, 1e-205, 1e-100, 1.0}, found);  // separated, but c_0 subnormal
  EXPECT_FALSE(found);
}

TEST(SeparatedRealRoots, PolynomialRootsTakeThisPathAndAgreeWithTheQr) {
  // Polynomial::roots() answers both kinds: a separated case (this path) and, for the
  // same polynomial times a complex pair, the QR; the real roots agree.
  const Polynomial real_only = Polynomial::from_roots({C(-0.2), C(-3.0), C(-45.0), C(-700.0)});
  const Polynomial with_pair = real_only * Polynomial{2.0, 2.0, 1.0};  // s^2 + 2 s + 2: -1 +- 1j
  bool found = false;
  separated(real_only, found);
  ASSERT_TRUE(found);
  separated(with_pair, found);
  ASSERT_FALSE(found);
  const std::vector<C> a = real_only.roots(), b = with_pair.roots();
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 6u);
  std::vector<double> b_real;
  for (const C& z : b) {
    if (z.imag() == 0.0) b_real.push_back(z.real());
  }
  ASSERT_EQ(b_real.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(a[i].real(), b_real[i], 1e-12 * std::abs(b_real[i]));
}

}  // namespace
}  // namespace ctrlsweep
