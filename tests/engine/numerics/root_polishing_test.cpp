#include "engine/numerics/root_polishing.hpp"

#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "engine/design/cdm.hpp"
#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {
namespace {

using Complex = std::complex<double>;
using LComplex = std::complex<long double>;

// The root of p (coefficients lowest first, taken as exact) nearest `start`, by Newton in
// long double: an independent reference for simple roots.
Complex long_double_root(const std::vector<double>& c, Complex start) {
  LComplex z(start.real(), start.imag());
  for (int iteration = 0; iteration < 50; ++iteration) {
    LComplex value = c.back(), slope = 0.0L;
    for (std::size_t i = c.size() - 1; i-- > 0;) {
      slope = slope * z + value;
      value = value * z + static_cast<long double>(c[i]);
    }
    if (slope == 0.0L) break;
    const LComplex step = value / slope;
    z -= step;
    if (std::abs(step) <= 1e-19L * std::abs(z)) break;
  }
  return {static_cast<double>(z.real()), static_cast<double>(z.imag())};
}

double worst_relative_error(const std::vector<double>& c, const std::vector<Complex>& roots) {
  double worst = 0.0;
  for (const Complex& r : roots) worst = std::max(worst, std::abs(r - long_double_root(c, r)) / std::abs(r));
  return worst;
}

TEST(RootPolishing, CdmOrder20RootsAreAsAccurateAsTheirCondition) {
  // gamma_i = 1.8: the QR's roots were 2e-10 off (numpy's 2e-13); polished, 1e-14.
  const Polynomial p = cdm_polynomial({.order = 20, .tau = 1.0, .gamma = std::vector<double>(19, 1.8)});
  const std::vector<Complex> roots = p.roots();
  ASSERT_EQ(roots.size(), 20u);
  EXPECT_LE(worst_relative_error(p.coefficients(), roots), 1e-13);
  for (const Complex& r : roots) {
    EXPECT_LE(root_backward_error(p.coefficients(), r), 20 * kAcceptedBackwardError * std::numeric_limits<double>::epsilon());
  }
}

TEST(RootPolishing, PerturbedRootsReturnToTheExactOnes) {
  // (s + 1)(s + 2)(s^2 + 2 s + 5)(s + 7): roots perturbed by 1e-7 relative come back to
  // rounding, real ones stay real and the pair stays conjugate.
  const std::vector<Complex> exact{-1.0, -2.0, {-1.0, 2.0}, {-1.0, -2.0}, -7.0};
  const Polynomial p = Polynomial::from_roots(exact);
  std::vector<Complex> roots;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    roots.push_back(exact[i] * (1.0 + 1e-7 * static_cast<double>(i + 1)));
    if (exact[i].imag() < 0.0) roots.back() = std::conj(roots[i - 1]);
  }
  polish_roots(p.coefficients(), roots);
  for (std::size_t i = 0; i < exact.size(); ++i) {
    EXPECT_NEAR(std::abs(roots[i] - exact[i]) / std::abs(exact[i]), 0.0, 1e-14) << i;
    if (exact[i].imag() == 0.0) {
      EXPECT_EQ(roots[i].imag(), 0.0) << i;
    }
  }
  EXPECT_EQ(roots[3], std::conj(roots[2]));
}

TEST(RootPolishing, BackwardStableRootsAreLeftAsTheyAre) {
  const Polynomial p = Polynomial::from_roots({-1.0, -3.0, {-0.5, 4.0}, {-0.5, -4.0}});
  const std::vector<Complex> exact{-1.0, -3.0, {-0.5, 4.0}, {-0.5, -4.0}};
  std::vector<Complex> roots = exact;
  polish_roots(p.coefficients(), roots);
  EXPECT_EQ(roots, exact);
}

TEST(RootPolishing, ARepeatedRootDoesNotScatter) {
  // (s + 1)^3 (s + 5): the triple root is as good as rounding makes it (~eps^(1/3)); the
  // polishing must not move it farther, nor the simple root off.
  const Polynomial p = Polynomial::from_roots({-1.0, -1.0, -1.0, -5.0});
  const std::vector<Complex> roots = p.roots();
  for (const Complex& r : roots) {
    const double distance = std::min(std::abs(r + 1.0), std::abs(r + 5.0));
    EXPECT_LE(distance, 1e-4) << r;
  }
}

}  // namespace
}  // namespace ctrlsweep
