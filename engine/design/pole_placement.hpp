#pragma once
// Single-input state-feedback pole placement by Ackermann's formula, u = -K x:
//   K = [0 ... 0 1] W_c^{-1} phi(A),  W_c = [B, AB, ..., A^{n-1} B],
// where phi is the monic target characteristic polynomial. The result is verified by
// the eigenvalues of A - B K.

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

struct PolePlacementOptions {
  // Reciprocal condition number of W_c below which the pair counts as uncontrollable.
  double uncontrollable_rcond = 1e-12;
  // Whether to compute the target's roots and compare the placed poles with them
  // (target_roots, max_relative_pole_error); a caller that checks the characteristic
  // polynomial's coefficients instead saves a root search.
  bool compare_with_target_roots = true;
};

struct PolePlacementResult {
  Eigen::RowVectorXd gain;                      // K (1 x n)
  Eigen::MatrixXd closed_loop;                  // A - B K
  std::vector<std::complex<double>> poles;      // eigenvalues of A - B K, sorted
  std::vector<std::complex<double>> target_roots;  // roots of the target polynomial (empty: not compared)
  double max_relative_pole_error = 0.0;         // max_i |pole_i - target_i| / max(1, |target_i|); 0: not compared
  double controllability_rcond = 0.0;
};

// Ackermann's formula with the pair (A, B) prepared once for any number of targets: W_c,
// its LU, the controllability test and q^T = e_n^T W_c^{-1}; place() then costs n
// vector-matrix products and the eigenvalues of A - BK. Copyable and movable; place() is
// const.
class AckermannPlacement {
 public:
  // Throws InputError when A has no states or is not square, B is not an n x 1 column, or
  // (A, B) is uncontrollable (naming the rcond).
  AckermannPlacement(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const PolePlacementOptions& options = {});
  // Throws InputError when the target polynomial's degree differs from n.
  PolePlacementResult place(const Polynomial& target) const;

 private:
  Eigen::MatrixXd a_, b_;
  PolePlacementOptions options_;
  Eigen::RowVectorXd q_;
  double rcond_ = 0.0;
};

// AckermannPlacement(a, b, options).place(target): InputError as those throw.
PolePlacementResult place_poles_ackermann(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                          const Polynomial& target,
                                          const PolePlacementOptions& options = {});

// Pairs each computed pole with its nearest unmatched target and returns the largest
// relative distance |p - t| / max(1, |t|) (used to verify placements).
double max_relative_root_mismatch(const std::vector<std::complex<double>>& computed,
                                  const std::vector<std::complex<double>>& target);

}  // namespace ctrlsweep
