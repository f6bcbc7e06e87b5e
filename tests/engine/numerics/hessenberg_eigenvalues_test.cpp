// hessenberg_eigenvalues against independent references: matrices whose eigenvalues are
// known in closed form, Eigen's general EigenSolver on random Hessenberg matrices, and
// the backward error of polynomial roots through companion matrices.
#include "engine/numerics/hessenberg_eigenvalues.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

std::vector<C> eigenvalues_of(Eigen::MatrixXd h) {
  std::vector<C> values;
  EXPECT_TRUE(hessenberg_eigenvalues(h, values));
  EXPECT_EQ(values.size(), static_cast<std::size_t>(h.rows()));
  return values;
}

// Greatest distance from an expected eigenvalue to the nearest computed one, after
// matching each expected value to a distinct computed one.
double matched_distance(std::vector<C> computed, const std::vector<C>& expected) {
  double worst = 0.0;
  for (const C& e : expected) {
    auto nearest = std::min_element(computed.begin(), computed.end(),
                                    [&](const C& a, const C& b) { return std::abs(a - e) < std::abs(b - e); });
    worst = std::max(worst, std::abs(*nearest - e));
    computed.erase(nearest);
  }
  return worst;
}

Eigen::MatrixXd companion(const std::vector<double>& lowest_first) {
  const int n = static_cast<int>(lowest_first.size()) - 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 1; i < n; ++i) a(i, i - 1) = 1.0;
  for (int i = 0; i < n; ++i) a(i, n - 1) = -lowest_first[i] / lowest_first[n];
  return a;
}

TEST(HessenbergEigenvalues, SmallCasesInClosedForm) {
  EXPECT_TRUE(eigenvalues_of(Eigen::MatrixXd(0, 0)).empty());
  EXPECT_EQ(eigenvalues_of(Eigen::MatrixXd::Constant(1, 1, -3.5)), std::vector<C>{C(-3.5)});
  Eigen::MatrixXd rotation(2, 2);
  rotation << -1.0, 2.0, -2.0, -1.0;  // -1 +- 2j
  const std::vector<C> pair = eigenvalues_of(rotation);
  EXPECT_NEAR(matched_distance(pair, {C(-1, 2), C(-1, -2)}), 0.0, 1e-15);
  EXPECT_EQ(pair[0], std::conj(pair[1]));  // exactly conjugate
  EXPECT_EQ(matched_distance(eigenvalues_of(Eigen::MatrixXd::Zero(4, 4)), std::vector<C>(4, C(0.0))), 0.0);
}

TEST(HessenbergEigenvalues, TriangularMatrixGivesItsDiagonal) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(5, 5);
  const std::vector<double> diagonal{4.0, -1.0, 2.5, 1e-3, -7.0};
  for (int i = 0; i < 5; ++i) {
    h(i, i) = diagonal[i];
    for (int j = i + 1; j < 5; ++j) h(i, j) = 0.3 * (i + 1) - 0.2 * j;
  }
  std::vector<C> expected(diagonal.begin(), diagonal.end());
  EXPECT_EQ(matched_distance(eigenvalues_of(h), expected), 0.0);
}

// The cyclic shift (companion of s^n - 1) is the classic matrix on which the unshifted
// and plain Francis iterations stall: convergence needs the exceptional shifts.
TEST(HessenbergEigenvalues, CyclicShiftConvergesToTheRootsOfUnity) {
  for (int n : {2, 3, 4, 5, 8}) {
    std::vector<double> c(n + 1, 0.0);
    c[0] = -1.0;
    c[n] = 1.0;
    std::vector<C> expected;
    for (int k = 0; k < n; ++k) expected.push_back(std::polar(1.0, 2.0 * std::numbers::pi * k / n));
    EXPECT_LT(matched_distance(eigenvalues_of(companion(c)), expected), 1e-13) << "n = " << n;
  }
}

TEST(HessenbergEigenvalues, AgreesWithEigensGeneralSolverOnRandomHessenbergMatrices) {
  std::mt19937 generator(20261215);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 15;
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = std::max(0, i - 1); j < n; ++j) h(i, j) = entry(generator);
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> reference(h, /*computeEigenvectors=*/false);
    std::vector<C> expected;
    for (int i = 0; i < n; ++i) expected.emplace_back(reference.eigenvalues()(i));
    // Random matrices are well conditioned enough that both backward-stable solvers agree
    // to a small multiple of the rounding of the matrix norm.
    EXPECT_LT(matched_distance(eigenvalues_of(h), expected), 1e-11 * std::max(1.0, h.norm())) << "trial " << trial;
  }
}

// general_eigenvalues (Householder reduction, then the QR here) on random full matrices,
// against Eigen's general solver; and on a matrix whose eigenvalues are known.
TEST(HessenbergEigenvalues, GeneralMatricesAgreeWithEigensGeneralSolver) {
  std::mt19937 generator(20261222);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 16;
    Eigen::MatrixXd m(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) m(i, j) = entry(generator);
    }
    const Eigen::EigenSolver<Eigen::MatrixXd> reference(m, /*computeEigenvectors=*/false);
    std::vector<C> expected;
    for (int i = 0; i < n; ++i) expected.emplace_back(reference.eigenvalues()(i));
    const std::vector<C> computed = general_eigenvalues(m);
    ASSERT_EQ(computed.size(), expected.size());
    EXPECT_LT(matched_distance(computed, expected), 1e-11 * std::max(1.0, m.norm())) << "trial " << trial;
  }
  // T diag(-1, -2, -3, -4 +- 5j block) T^{-1} with a dense T.
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(5, 5);
  d(0, 0) = -1.0, d(1, 1) = -2.0, d(2, 2) = -3.0, d(3, 3) = -4.0, d(4, 4) = -4.0, d(3, 4) = 5.0, d(4, 3) = -5.0;
  Eigen::MatrixXd t(5, 5);
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) t(i, j) = 1.0 / (1.0 + i + j) + (i == j ? 1.0 : 0.0);
  }
  const std::vector<C> known{-1.0, -2.0, -3.0, C(-4.0, 5.0), C(-4.0, -5.0)};
  EXPECT_LT(matched_distance(general_eigenvalues(t * d * t.inverse()), known), 1e-12);
  EXPECT_TRUE(general_eigenvalues(Eigen::MatrixXd(0, 0)).empty());
}

// Roots through the companion matrix, as Polynomial::roots uses them: the backward error
// |P(z)| / sum |a_i| |z|^i stays at rounding level, whatever the root's conditioning
// (a fourfold root, roots spread over six decades, roots on the imaginary axis).
TEST(HessenbergEigenvalues, PolynomialRootsHaveRoundingLevelBackwardError) {
  const std::vector<std::vector<C>> cases{
      {C(-1), C(-1), C(-1), C(-1)},
      {C(-1e-3), C(-1e-2), C(-1e-1), C(-1), C(-10), C(-100), C(-1e3)},
      {C(0, 1), C(0, -1), C(0, 2), C(0, -2), C(-0.5)},
      {C(-0.3, 4), C(-0.3, -4), C(-0.31, 4), C(-0.31, -4), C(-2), C(-2.0001)},
  };
  for (const auto& roots : cases) {
    const Polynomial p = Polynomial::from_roots(roots);
    const std::vector<C> computed = p.roots();
    ASSERT_EQ(computed.size(), roots.size());
    for (const C& z : computed) {
      C value = 0.0;
      double scale = 0.0;
      for (int i = p.degree(); i >= 0; --i) {
        value = value * z + p.coefficient(i);
        scale = scale * std::abs(z) + std::abs(p.coefficient(i));
      }
      EXPECT_LT(std::abs(value) / scale, 1e-14) << "root " << z;
    }
    // Conjugate pairs come out exactly conjugate.
    for (const C& z : computed) {
      if (z.imag() == 0.0) continue;
      EXPECT_NE(std::find(computed.begin(), computed.end(), std::conj(z)), computed.end()) << z;
    }
  }
}

// The small root of a quadratic through its companion matrix keeps its relative accuracy
// (the textbook 2 x 2 formula x + (p + sign(p) z) cancelled: (s + 1e-17)(s + 1) came out
// with a root at exactly 0), and a tiny root beside huge coefficients is not deflated away.
TEST(HessenbergEigenvalues, SmallRootsKeepTheirRelativeAccuracy) {
  for (const auto& [small, large] : std::vector<std::pair<double, double>>{
           {0.3, 7e5}, {1e-12, 1.0}, {1e-17, 1.0}, {2.5e-9, 4e3}}) {
    const std::vector<C> roots = Polynomial::from_roots({C(-small), C(-large)}).roots();
    ASSERT_EQ(roots.size(), 2u);
    EXPECT_NEAR(roots[1].real() / -small, 1.0, 1e-14) << small << ", " << large;
    EXPECT_NEAR(roots[0].real() / -large, 1.0, 1e-14) << small << ", " << large;
  }
  // Lowest power first: the smallest root is -c0/c1 to far below rounding of c1 z.
  const Polynomial p({-8.4586e-15, -1.3399e13, 202.7, -0.00728});
  const std::vector<C> roots = p.roots();
  const auto tiny = std::min_element(roots.begin(), roots.end(),
                                     [](const C& a, const C& b) { return std::abs(a) < std::abs(b); });
  EXPECT_NEAR(tiny->real() / (8.4586e-15 / -1.3399e13), 1.0, 1e-12);
  EXPECT_EQ(tiny->imag(), 0.0);
}

// Entries near the ends of the double range: scaled by a power of two first, so no
// product overflows to infinity or underflows to zero.
TEST(HessenbergEigenvalues, ExtremeMagnitudesNeitherOverflowNorUnderflow) {
  Eigen::MatrixXd huge(2, 2);
  huge << 1e200, 1e200, -1e200, 1e200;  // 1e200 (1 +- j)
  EXPECT_LT(matched_distance(eigenvalues_of(huge), {C(1e200, 1e200), C(1e200, -1e200)}) / 1e200, 1e-15);
  Eigen::MatrixXd unit(3, 3);
  unit << 1.0, 2.0, -1.0, 0.5, -3.0, 2.0, 0.0, 0.25, 1.5;
  const Eigen::EigenSolver<Eigen::MatrixXd> reference(unit, /*computeEigenvectors=*/false);
  std::vector<C> expected;
  for (int i = 0; i < 3; ++i) expected.emplace_back(1e-160 * C(reference.eigenvalues()(i)));
  EXPECT_LT(matched_distance(eigenvalues_of(1e-160 * unit), expected) / 1e-160, 1e-13);
}

TEST(HessenbergEigenvalues, TinyBulgesBesideUnitEntriesConverge) {
  // Rows of t = 1e-150 .. 1e-160 under a row of O(1): the bulge columns chased through
  // the lower rows have squares at or below the smallest normal double. The iteration
  // converges, the large eigenvalue is exact to rounding and the small ones are within
  // the rounding of the matrix (eps |H|, absolute, as for LAPACK, which returns them as 0),
  // against Eigen's general solver.
  for (double tiny : {1e-150, 1e-155, 1e-160}) {
    SCOPED_TRACE(::testing::Message() << "tiny = " << tiny);
    Eigen::MatrixXd h(4, 4);
    h << 1.0, 2.0, -1.0, 0.5,  //
        tiny, -tiny, 2.0 * tiny, tiny,  //
        0.0, 0.5 * tiny, tiny, -tiny,  //
        0.0, 0.0, 0.25 * tiny, 3.0 * tiny;
    const Eigen::EigenSolver<Eigen::MatrixXd> reference(h, /*computeEigenvectors=*/false);
    std::vector<C> expected;
    for (int i = 0; i < 4; ++i) expected.emplace_back(reference.eigenvalues()(i));
    EXPECT_LT(matched_distance(eigenvalues_of(h), expected), 1e-15);
  }
}

}  // namespace
}  // namespace ctrlsweep
