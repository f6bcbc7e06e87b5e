#pragma once
// State-feedback design for a single-input plant x' = A x + B u, y = C x (D = 0):
// u = -K x + N r with K by pole placement (Ackermann) so that det(sI - A + BK) is the
// target, and the reference gain N = -1 / (C (A - BK)^{-1} B) for unit DC gain from r
// to y. With A_p = det(sI - A) and P = det(sI - A + BK) (both monic),
//     y / r = N B_p / P,   u / r = N A_p / P,   L = K (sI - A)^{-1} B = (P - A_p) / A_p,
// where B_p / A_p = C (sI - A)^{-1} B: state feedback moves the poles, not the zeros, and
// the loop broken at the plant input has the return difference 1 + L = P / A_p.

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "engine/design/pole_placement.hpp"
#include "engine/models/state_space.hpp"
#include "engine/models/transfer_function.hpp"
#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

struct StateFeedbackDesign {
  PolePlacementResult placement;  // K, the closed-loop eigenvalues, the controllability rcond
  double reference_gain = 0.0;    // N
  Polynomial plant_characteristic;   // A_p = det(sI - A), monic
  Polynomial plant_numerator;        // B_p, C (sI - A)^{-1} B = B_p / A_p
  Polynomial characteristic;         // P from the eigenvalues of A - BK, monic
  // max_i |characteristic_i - target_i| / |target_i| over the nonzero target coefficients
  // (target made monic).
  double max_coefficient_error = 0.0;
  TransferFunction open_loop{Polynomial{0.0}, Polynomial{1.0}};  // (P - A_p) / A_p
};

// The plant's half of the design, prepared once for any number of targets: the checks,
// Ackermann's controllability factorization, A_p = det(sI - A) and B_p. Copyable and
// movable; design() is const.
class StateFeedbackDesigner {
 public:
  // Throws InputError for D != 0, more than one input or output, or an uncontrollable
  // pair (A, B).
  explicit StateFeedbackDesigner(const StateSpace& plant, const PolePlacementOptions& options = {});
  // Throws InputError for a target of another degree than the plant's order, or a zero DC
  // gain from u to y (N undefined).
  StateFeedbackDesign design(const Polynomial& target) const;

  const StateSpace& plant() const { return plant_; }
  const PolePlacementOptions& options() const { return options_; }

 private:
  // plant.a() once the plant passes the checks above (they precede the placement's).
  static const Eigen::MatrixXd& checked_pair(const StateSpace& plant);

  StateSpace plant_;
  PolePlacementOptions options_;
  AckermannPlacement placement_;
  Polynomial plant_characteristic_, plant_numerator_;
};

// StateFeedbackDesigner(plant, options).design(target): InputError as those throw.
StateFeedbackDesign design_state_feedback(const StateSpace& plant, const Polynomial& target,
                                          const PolePlacementOptions& options = {});

// The numerator N of c (sI - A)^{-1} b = N / a_p for a monic a_p = det(sI - A), from the
// Markov parameters h_k = c A^k b: N_{n-1-j} = sum_{i=0..j} a_{n-i} h_{j-i}. A Markov
// parameter that is exactly zero (C B = 0 for relative degree 2) gives an exactly zero
// coefficient, where a difference of determinants would leave rounding.
Polynomial markov_numerator(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                            const Polynomial& a_p);

// max_i |p_i - q_i| / |q_i| over the nonzero coefficients of q (p and q of one degree).
double max_relative_coefficient_error(const Polynomial& p, const Polynomial& q);

}  // namespace ctrlsweep
