#include "engine/design/pole_placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/numerics/hessenberg_eigenvalues.hpp"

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

AckermannPlacement::AckermannPlacement(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                       const PolePlacementOptions& options)
    : a_(a), b_(b), options_(options) {
  const auto n = a.rows();
  if (n == 0) throw InputError("pole placement needs a system with at least one state");
  if (a.cols() != n || b.rows() != n || b.cols() != 1) {
    throw InputError(fmt::format("pole placement needs square A and a single-input B column; "
                                 "got A {}x{}, B {}x{}",
                                 a.rows(), a.cols(), b.rows(), b.cols()));
  }
  Eigen::MatrixXd controllability(n, n);
  controllability.col(0) = b;
  for (Eigen::Index i = 1; i < n; ++i) controllability.col(i) = a * controllability.col(i - 1);

  Eigen::FullPivLU<Eigen::MatrixXd> lu(controllability);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(controllability);
  const auto& sigma = svd.singularValues();
  rcond_ = sigma(0) > 0.0 ? sigma(n - 1) / sigma(0) : 0.0;
  if (!(rcond_ > options.uncontrollable_rcond)) {
    throw InputError(fmt::format("the pair (A, B) is uncontrollable: the controllability matrix "
                                 "has reciprocal condition number {:.3g} (rank {} of {})",
                                 rcond_, lu.rank(), n));
  }
  // Last row of W_c^{-1}: solve W_c^T q = e_n.
  Eigen::VectorXd e_n = Eigen::VectorXd::Zero(n);
  e_n(n - 1) = 1.0;
  const Eigen::VectorXd q_column = lu.transpose().solve(e_n);
  q_ = q_column.transpose();
}

PolePlacementResult AckermannPlacement::place(const Polynomial& target) const {
  const auto n = a_.rows();
  const Polynomial phi = target.monic();
  if (phi.degree() != n) {
    throw InputError(fmt::format("target polynomial has degree {} but the system has {} states",
                                 phi.degree(), n));
  }
  // K = q^T phi(A) by Horner's rule on the row vector, r <- r A + phi_i q^T: n
  // vector-matrix products where phi(A) itself would take n matrix products.
  PolePlacementResult result;
  Eigen::RowVectorXd gain = phi.coefficient(static_cast<int>(n)) * q_, product(n);
  for (int i = static_cast<int>(n) - 1; i >= 0; --i) {
    product.noalias() = gain * a_;
    gain = product + phi.coefficient(i) * q_;
  }
  result.gain = std::move(gain);
  result.controllability_rcond = rcond_;
  result.closed_loop = a_ - b_ * result.gain;
  result.poles = general_eigenvalues(result.closed_loop);
  const auto by_real_then_imag = [](const std::complex<double>& x, const std::complex<double>& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(result.poles.begin(), result.poles.end(), by_real_then_imag);
  if (options_.compare_with_target_roots) {
    result.target_roots = phi.roots();
    result.max_relative_pole_error = max_relative_root_mismatch(result.poles, result.target_roots);
  }
  return result;
}

PolePlacementResult place_poles_ackermann(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                          const Polynomial& target,
                                          const PolePlacementOptions& options) {
  return AckermannPlacement(a, b, options).place(target);
}

}  // namespace ctrlsweep
