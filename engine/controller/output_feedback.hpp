#pragma once
// Output-feedback design by the Diophantine equation: for a plant G = B_p/A_p of order n
// and a target characteristic polynomial P of degree n + m, the controller K = B_c/A_c of
// order m with
//     A_c A_p + B_c B_p = P,
// in the two-degree-of-freedom form (Astrom and Wittenmark's R u = T r - S y)
//     A_c u = t0 r - B_c y,   t0 = P(0) / B_p(0),
// so the reference reaches the output through t0 B_p / P alone: unit DC gain, and the
// target's own step response whenever the plant has no finite zeros (B_p constant). The
// loop, broken at the plant input or output, is L = B_c B_p / (A_c A_p).
//
// Unknowns and equations: A_c and B_c have m + 1 coefficients each, P has n + m + 1. The
// equation is square, and has one solution when A_p and B_p are coprime, for
//     m = n - 1 + integral           (a proper controller), or
//     m = n + integral               (strictly proper: B_c's s^m coefficient is zero),
// where `integral` asks for A_c(0) = 0 (integral action). Other orders are refused: a
// lower one cannot place every coefficient, a higher one leaves coefficients the design
// would have to invent. A common factor of A_p and B_p makes the Sylvester matrix
// singular: refused, naming the shared root.
//
// The system is solved with its columns scaled to unit norm (CRA coefficients span
// decades) by a pivoted QR and one step of iterative refinement; the characteristic
// polynomial is then recomputed from the solved coefficients and compared with P.

#include <vector>

#include <Eigen/QR>

#include "engine/models/transfer_function.hpp"
#include "engine/numerics/polynomial.hpp"

namespace ctrlsweep {

struct OutputFeedbackOptions {
  int controller_order = -1;  // m; -1: n - 1 + integral (the proper controller)
  bool integral = false;      // A_c(0) = 0
  // Reciprocal condition estimate of the scaled Sylvester matrix (|r_nn| / |r_11| of its
  // pivoted QR) below which A_p and B_p count as having a common factor.
  double common_factor_rcond = 1e-13;
};

struct OutputFeedbackDesign {
  TransferFunction controller{Polynomial{1.0}, Polynomial{1.0}};  // B_c / A_c
  Polynomial characteristic;      // A_c A_p + B_c B_p from the solved coefficients
  double reference_gain = 0.0;    // t0 = P(0) / B_p(0)
  int controller_order = 0;       // m
  bool strictly_proper = false;   // m = n + integral
  double sylvester_rcond = 0.0;   // |r_nn| / |r_11| of the scaled matrix's pivoted QR
  // max_i |characteristic_i - P_i| / |P_i| over the nonzero coefficients of P.
  double max_coefficient_error = 0.0;
};

// Minimum controller order for a plant of order n: n - 1 + integral.
int minimum_controller_order(int plant_order, bool integral);

// The plant's half of the design, prepared once for any number of targets: the checks of
// the plant and the orders, the scaled Sylvester matrix, its pivoted QR and the
// common-factor test (a sweep over targets for one plant factors it once). Copyable and
// movable; design() is const, so one designer serves several threads.
class OutputFeedbackDesigner {
 public:
  // Throws InputError for an improper plant, a plant of order 0, an order that leaves the
  // equation unsolvable or underdetermined, a common factor of A_p and B_p, or B_p(0) = 0
  // (no reference gain gives unit DC gain).
  explicit OutputFeedbackDesigner(const TransferFunction& plant, const OutputFeedbackOptions& options = {});

  // Throws InputError for a target whose degree is not n + m, and where the solved
  // controller is not finite or loses its leading coefficient.
  OutputFeedbackDesign design(const Polynomial& target) const;

  const TransferFunction& plant() const { return plant_; }
  const OutputFeedbackOptions& options() const { return options_; }

 private:
  struct Unknown {
    bool numerator;  // a coefficient of B_c (else of A_c)
    int power;
  };
  TransferFunction plant_;
  OutputFeedbackOptions options_;
  int n_ = 0, m_ = 0;
  bool strictly_proper_ = false;
  std::vector<Unknown> unknowns_;
  Eigen::MatrixXd scaled_;                 // the Sylvester matrix, rows and columns scaled by powers of two
  Eigen::VectorXd row_scale_, col_scale_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  double rcond_ = 0.0;
};

// OutputFeedbackDesigner(plant, options).design(target).
OutputFeedbackDesign design_output_feedback(const TransferFunction& plant, const Polynomial& target,
                                            const OutputFeedbackOptions& options = {});

}  // namespace ctrlsweep
