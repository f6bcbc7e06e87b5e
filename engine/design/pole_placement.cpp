#include "engine/design/pole_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {

double max_relative_root_mismatch(const std::vector<std::complex<double>>& computed,
                                  const std::vector<std::complex<double>>& target) {
  if (computed.size() != target.size()) return std::numeric_limits<double>::infinity();
  std::vector<bool> used(target.size(), false);
  double worst = 0.0;
  for (const auto& p : computed) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t j = 0; j < target.size(); ++j) {
      if (used[j]) continue;
      const double distance = std::abs(p - target[j]) / std::max(1.0, std::abs(target[j]));
      if (distance < best) {
        best = distance;
        best_index = j;
      }
    }
    used[best_index] = true;
    worst = std::max(worst, best);
  }
  return worst;
}

PolePlacementResult place_poles_ackermann(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                          const Polynomial& target,
                                          const PolePlacementOptions& options) {
  const auto n = a.rows();
  if (a.cols() != n || b.rows() != n || b.cols() != 1) {
    throw InputError(fmt::format("pole placement needs square A and a single-input B column; "
                                 "got A {}x{}, B {}x{}",
                                 a.rows(), a.cols(), b.rows(), b.cols()));
  }
  const Polynomial phi = target.monic();
  if (phi.degree() != n) {
    throw InputError(fmt::format("target polynomial has degree {} but the system has {} states",
                                 phi.degree(), n));
  }
  Eigen::MatrixXd controllability(n, n);
  controllability.col(0) = b;
  for (Eigen::Index i = 1; i < n; ++i) controllability.col(i) = a * controllability.col(i - 1);

  Eigen::FullPivLU<Eigen::MatrixXd> lu(controllability);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(controllability);
  const auto& sigma = svd.singularValues();
  const double rcond = sigma(0) > 0.0 ? sigma(n - 1) / sigma(0) : 0.0;
  if (!(rcond > options.uncontrollable_rcond)) {
    throw InputError(fmt::format("the pair (A, B) is uncontrollable: the controllability matrix "
                                 "has reciprocal condition number {:.3g} (rank {} of {})",
                                 rcond, lu.rank(), n));
  }

  // phi(A) by Horner's rule.
  Eigen::MatrixXd phi_a = Eigen::MatrixXd::Identity(n, n) * phi.coefficient(static_cast<int>(n));
  for (int i = static_cast<int>(n) - 1; i >= 0; --i) {
    phi_a = phi_a * a + Eigen::MatrixXd::Identity(n, n) * phi.coefficient(i);
  }
  // Last row of W_c^{-1}: solve W_c^T q = e_n.
  Eigen::VectorXd e_n = Eigen::VectorXd::Zero(n);
  e_n(n - 1) = 1.0;
  const Eigen::VectorXd q = lu.transpose().solve(e_n);

  PolePlacementResult result;
  result.gain = q.transpose() * phi_a;
  result.controllability_rcond = rcond;
  const Eigen::MatrixXd closed_loop = a - b * result.gain;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(closed_loop, false);
  for (Eigen::Index i = 0; i < n; ++i) result.poles.push_back(solver.eigenvalues()(i));
  result.target_roots = phi.roots();
  const auto by_real_then_imag = [](const std::complex<double>& x, const std::complex<double>& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(result.poles.begin(), result.poles.end(), by_real_then_imag);
  result.max_relative_pole_error = max_relative_root_mismatch(result.poles, result.target_roots);
  return result;
}

}  // namespace ctrlsweep
