#include "engine/numerics/polynomial.hpp"

#include <string>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

TEST(Polynomial, HighestFirstIsReversedStorage) {
  const Polynomial p = Polynomial::from_highest_first({1, 21, 130, 218, 180});
  EXPECT_EQ(p.degree(), 4);
  EXPECT_EQ(p.coefficient(0), 180);
  EXPECT_EQ(p.coefficient(4), 1);
  EXPECT_EQ(p.highest_first(), (std::vector<double>{1, 21, 130, 218, 180}));
}

TEST(Polynomial, EvaluatesByHorner) {
  const Polynomial p{1.0, -3.0, 2.0};  // 2 s^2 - 3 s + 1
  EXPECT_DOUBLE_EQ(p(2.0), 3.0);
  const C value = p.evaluate(C(0.0, 1.0));  // -2 - 3j + 1
  EXPECT_DOUBLE_EQ(value.real(), -1.0);
  EXPECT_DOUBLE_EQ(value.imag(), -3.0);
}

TEST(Polynomial, MultipliesAndAdds) {
  const Polynomial a{1.0, 1.0}, b{-1.0, 1.0};  // (s + 1)(s - 1) = s^2 - 1
  EXPECT_EQ((a * b).coefficients(), (std::vector<double>{-1.0, 0.0, 1.0}));
  EXPECT_EQ((a + b).coefficients(), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ((a - b).coefficients(), (std::vector<double>{2.0, 0.0}));
  EXPECT_EQ(Polynomial({0.0, 3.0, 5.0}).derivative().coefficients(), (std::vector<double>{3.0, 10.0}));
}

TEST(Polynomial, TrimsLeadingZeros) {
  const Polynomial p{2.0, 1.0, 0.0, 0.0};
  EXPECT_EQ(p.degree(), 1);
  EXPECT_EQ(p.trimmed().coefficients().size(), 2u);
  EXPECT_EQ(p.roots().size(), 1u);
  EXPECT_DOUBLE_EQ(p.roots()[0].real(), -2.0);
}

TEST(Polynomial, RootsOfKnownFactorisation) {
  const Polynomial p = Polynomial::from_roots({C(-1, 1), C(-1, -1), C(-9, 0), C(-10, 0)});
  EXPECT_EQ(p.highest_first(), (std::vector<double>{1, 21, 130, 218, 180}));
  const auto roots = p.roots();
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0].real(), -10.0, 1e-12);
  EXPECT_NEAR(roots[1].real(), -9.0, 1e-12);
  EXPECT_NEAR(roots[2].real(), -1.0, 1e-12);
  EXPECT_NEAR(std::abs(roots[2].imag()), 1.0, 1e-12);
}

TEST(Polynomial, RootsAtTheOriginAreExact) {
  const Polynomial p = Polynomial::from_highest_first({1, 3, 2, 0, 0});  // s^2 (s+1)(s+2)
  const auto roots = p.roots();
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0].real(), -2.0, 1e-12);
  EXPECT_EQ(roots[2], C(0.0));
  EXPECT_EQ(roots[3], C(0.0));
}

TEST(Polynomial, ComplexCoefficientRoots) {
  // (s - j)(s - (1 + 2j)) = s^2 - (1 + 3j) s + (-2 + j)
  const ComplexPolynomial p = ComplexPolynomial::from_highest_first({C(1), C(-1, -3), C(-2, 1)});
  const auto roots = p.roots();
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(std::abs(roots[0] - C(0, 1)), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(roots[1] - C(1, 2)), 0.0, 1e-12);
}

// A companion matrix with an infinite entry (-c_0 / c_n overflows) used to keep the
// balancing halving an infinite column norm forever (`design cra --order 70` never
// answered). Now the roots come back, or the QR's failure as an InputError.
TEST(Polynomial, RootsReturnWhenTheCompanionMatrixOverflows) {
  const Polynomial p{1e300, 1.0, 1e-300};
  try {
    const auto roots = p.roots();
    EXPECT_EQ(roots.size(), 2u);
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("QR iteration did not converge"), std::string::npos) << error.what();
  }
}

TEST(Polynomial, ZeroPolynomialHasNoRoots) {
  EXPECT_THROW(Polynomial({0.0, 0.0}).roots(), InputError);
  EXPECT_THROW(Polynomial({0.0}).monic(), InputError);
  EXPECT_TRUE(Polynomial({7.0}).roots().empty());
}

}  // namespace
}  // namespace ctrlsweep
