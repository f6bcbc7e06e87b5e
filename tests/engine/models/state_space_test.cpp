#include "engine/models/state_space.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

// C (sI - A)^{-1} B + D at s.
C evaluate(const StateSpace& ss, C s) {
  const Eigen::MatrixXcd resolvent =
      (s * Eigen::MatrixXcd::Identity(ss.states(), ss.states()) - ss.a().cast<C>()).inverse();
  return (ss.c().cast<C>() * resolvent * ss.b().cast<C>())(0, 0) + ss.d()(0, 0);
}

TEST(StateSpace, RealizationReproducesTheTransferFunction) {
  const TransferFunction tf(Polynomial::from_highest_first({2.0, -1.0, 3.0, 0.5}),
                            Polynomial::from_highest_first({4.0, 2.0, 5.0, 1.0}));
  const StateSpace ss = StateSpace::from_transfer_function(tf);
  EXPECT_EQ(ss.states(), 3);
  for (C s : {C(0.3, 0.0), C(0.0, 2.0), C(-1.5, 0.7)}) {
    EXPECT_NEAR(std::abs(evaluate(ss, s) - tf(s)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(evaluate(ss.balanced(), s) - tf(s)), 0.0, 1e-12);
  }
}

TEST(StateSpace, BalancingKeepsPolesAndEvensNorms) {
  // CRA-like coefficients spanning many decades.
  const TransferFunction tf = TransferFunction::all_pole(
      Polynomial::from_highest_first({1e-8, 1e-5, 1e-2, 1.0, 1.0}));
  const StateSpace ss = StateSpace::from_transfer_function(tf);
  const StateSpace balanced = ss.balanced();
  EXPECT_LT(balanced.a().norm(), ss.a().norm());
  auto p = ss.poles(), q = balanced.poles();
  std::sort(p.begin(), p.end(), [](C a, C b) { return a.real() < b.real(); });
  std::sort(q.begin(), q.end(), [](C a, C b) { return a.real() < b.real(); });
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(std::abs(p[i] - q[i]) / std::abs(p[i]), 0.0, 1e-7);
}

TEST(StateSpace, RejectsImproperAndInconsistent) {
  EXPECT_THROW(StateSpace::from_transfer_function(
                   TransferFunction(Polynomial{0.0, 0.0, 1.0}, Polynomial{1.0, 1.0})),
               InputError);
  EXPECT_THROW(StateSpace(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 1),
                          Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(1, 1)),
               InputError);
}

}  // namespace
}  // namespace ctrlsweep
