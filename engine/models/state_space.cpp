#include "engine/models/state_space.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/numerics/balancing.hpp"

namespace ctrlsweep {

StateSpace::StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d)
    : a_(std::move(a)), b_(std::move(b)), c_(std::move(c)), d_(std::move(d)) {
  const auto n = a_.rows();
  if (a_.cols() != n || b_.rows() != n || c_.cols() != n || d_.rows() != c_.rows() ||
      d_.cols() != b_.cols()) {
    throw InputError(fmt::format(
        "inconsistent state-space dimensions: A {}x{}, B {}x{}, C {}x{}, D {}x{}", a_.rows(),
        a_.cols(), b_.rows(), b_.cols(), c_.rows(), c_.cols(), d_.rows(), d_.cols()));
  }
}

StateSpace StateSpace::from_transfer_function(const TransferFunction& tf) {
  if (!tf.is_proper()) {
    throw InputError(fmt::format("transfer function is improper (numerator degree {} > "
                                 "denominator degree {})",
                                 tf.numerator().degree(), tf.denominator().degree()));
  }
  const Polynomial den = tf.denominator().monic();
  const double lead = tf.denominator().leading_coefficient();
  const int n = den.degree();
  std::vector<double> num(n + 1, 0.0);
  for (int i = 0; i <= tf.numerator().degree(); ++i) num[i] = tf.numerator().coefficient(i) / lead;

  // Controllable canonical form: x_{i}' = x_{i+1}, x_n' = -sum a_i x_{i+1} + u.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 1);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(1, n);
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(1, 1, num[n]);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    a(n - 1, i) = -den.coefficient(i);
    c(0, i) = num[i] - num[n] * den.coefficient(i);
  }
  if (n > 0) b(n - 1, 0) = 1.0;
  return StateSpace(a, b, c, d);
}

StateSpace StateSpace::balanced() const {
  const int n = states();
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd a = a_;
  balance_by_powers_of_two(a, &scale);
  // x = T z with T = diag(scale): A_z = T^{-1} A T, B_z = T^{-1} B, C_z = C T.
  Eigen::MatrixXd b = scale.cwiseInverse().asDiagonal() * b_;
  Eigen::MatrixXd c = c_ * scale.asDiagonal();
  return StateSpace(a, b, c, d_);
}

std::vector<std::complex<double>> StateSpace::poles() const {
  if (states() == 0) return {};
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a_, /*computeEigenvectors=*/false);
  const auto& values = solver.eigenvalues();
  return {values.data(), values.data() + values.size()};
}

}  // namespace ctrlsweep
