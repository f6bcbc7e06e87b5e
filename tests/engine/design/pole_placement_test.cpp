#include "engine/design/pole_placement.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
namespace {

using C = std::complex<double>;

TEST(PolePlacement, DoubleIntegratorHasKnownGains) {
  // x1' = x2, x2' = u; target s^2 + 3 s + 2 gives K = [2, 3].
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << 0, 1, 0, 0;
  b << 0, 1;
  const PolePlacementResult r = place_poles_ackermann(a, b, Polynomial::from_highest_first({1, 3, 2}));
  EXPECT_NEAR(r.gain(0), 2.0, 1e-12);
  EXPECT_NEAR(r.gain(1), 3.0, 1e-12);
  EXPECT_LT(r.max_relative_pole_error, 1e-12);
}

TEST(PolePlacement, EigenvaluesOfTheClosedLoopMatchTheTarget) {
  Eigen::MatrixXd a(3, 3), b(3, 1);
  a << 1, 2, 0, 0, -1, 3, 4, 0, 2;
  b << 1, 0, 1;
  const Polynomial target = Polynomial::from_roots({C(-1, 2), C(-1, -2), C(-5, 0)});
  const PolePlacementResult r = place_poles_ackermann(a, b, target);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a - b * r.gain);
  std::vector<C> eig(solver.eigenvalues().data(), solver.eigenvalues().data() + 3);
  EXPECT_LT(max_relative_root_mismatch(eig, {C(-1, 2), C(-1, -2), C(-5, 0)}), 1e-9);
}

TEST(PolePlacement, UncontrollablePairIsRejectedWithAClearMessage) {
  Eigen::MatrixXd a(2, 2), b(2, 1);
  a << -1, 0, 0, -2;
  b << 1, 0;  // the second mode is not reachable
  try {
    place_poles_ackermann(a, b, Polynomial::from_highest_first({1, 3, 2}));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("uncontrollable"), std::string::npos) << e.what();
  }
}

TEST(PolePlacement, DegreeMismatchIsRejected) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 2), b(2, 1);
  b << 0, 1;
  EXPECT_THROW(place_poles_ackermann(a, b, Polynomial::from_highest_first({1, 1})), InputError);
}

}  // namespace
}  // namespace ctrlsweep
