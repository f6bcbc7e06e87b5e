#pragma once
// StateSpace: x' = A x + B u, y = C x + D u (continuous time, real matrices).
// Value type (copyable, movable). Dimensions are checked on construction.
// Single- and multi-output systems are both allowed; the input may be multi-column, but
// the simulators in this engine drive single-input systems.

#include <Eigen/Core>

#include "engine/models/transfer_function.hpp"

namespace ctrlsweep {

class StateSpace {
 public:
  // Throws InputError on inconsistent dimensions.
  StateSpace(Eigen::MatrixXd a, Eigen::MatrixXd b, Eigen::MatrixXd c, Eigen::MatrixXd d);

  // Controllable canonical realization of a proper transfer function (state dimension =
  // degree of den). Throws InputError when the function is improper.
  static StateSpace from_transfer_function(const TransferFunction& tf);

  const Eigen::MatrixXd& a() const { return a_; }
  const Eigen::MatrixXd& b() const { return b_; }
  const Eigen::MatrixXd& c() const { return c_; }
  const Eigen::MatrixXd& d() const { return d_; }
  int states() const { return static_cast<int>(a_.rows()); }
  int inputs() const { return static_cast<int>(b_.cols()); }
  int outputs() const { return static_cast<int>(c_.rows()); }

  // Diagonal similarity T^{-1} A T with power-of-two entries (Parlett-Reinsch), so the
  // rows and columns of A have comparable norms. Exact in floating point (scaling by
  // powers of two), same input-output behaviour.
  StateSpace balanced() const;

  // Eigenvalues of A.
  std::vector<std::complex<double>> poles() const;

 private:
  Eigen::MatrixXd a_, b_, c_, d_;
};

}  // namespace ctrlsweep
