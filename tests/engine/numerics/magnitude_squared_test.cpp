#include "engine/numerics/magnitude_squared.hpp"

#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

TEST(MagnitudeSquared, SecondOrderPolynomial) {
  // |s^2 + 2 s + 5|^2 at s = jw: (5 - w^2)^2 + 4 w^2 = w^4 - 6 w^2 + 25.
  const Polynomial m = magnitude_squared(Polynomial{5.0, 2.0, 1.0});
  EXPECT_EQ(m.coefficients(), (std::vector<double>{25.0, -6.0, 1.0}));
}

TEST(MagnitudeSquared, AgreesWithTheComplexValueAtEveryFrequency) {
  const Polynomial p{3.0, -1.5, 0.25, 2.0, 0.5};
  const Polynomial m = magnitude_squared(p);
  for (double w : {0.0, 0.1, 0.7, 1.0, 2.5, 10.0}) {
    const double direct = std::norm(p.evaluate({0.0, w}));
    EXPECT_NEAR(m(w * w), direct, 1e-12 * (1.0 + direct)) << "w = " << w;
  }
}

TEST(MagnitudeSquared, IsOneGraeffeRootSquaring) {
  // p = (s + 1)(s + 2)(s + 3): |p(jw)|^2 = (w^2 + 1)(w^2 + 4)(w^2 + 9) = x^3 + 14 x^2 + 49 x + 36.
  const Polynomial p = Polynomial::from_roots({-1.0, -2.0, -3.0});
  EXPECT_EQ(magnitude_squared(p).coefficients(), (std::vector<double>{36.0, 49.0, 14.0, 1.0}));
}

TEST(MagnitudeSquared, BoundSumsTheTermsMagnitudes) {
  // c = {5, 2, 1}: x^0: 25; x^1: |2*2| + 2 |5*1| = 14; x^2: 1.
  const std::vector<double> c{5.0, 2.0, 1.0};
  std::vector<double> bound(3);
  magnitude_squared_into(c, true, bound);
  EXPECT_EQ(bound, (std::vector<double>{25.0, 14.0, 1.0}));
}

}  // namespace
}  // namespace ctrlsweep
