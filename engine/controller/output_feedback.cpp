#include "engine/controller/output_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/controller/state_feedback.hpp"

namespace ctrlsweep {
namespace {

// The pair of roots of a and b closest to each other (a common factor's root, when the
// Sylvester matrix is singular).
std::complex<double> closest_common_root(const Polynomial& a, const Polynomial& b) {
  std::complex<double> best{std::numeric_limits<double>::quiet_NaN(), 0.0};
  double distance = std::numeric_limits<double>::infinity();
  if (b.degree() < 1) return best;
  for (const auto& p : a.roots()) {
    for (const auto& z : b.roots()) {
      const double d = std::abs(p - z) / std::max(1.0, std::abs(p));
      if (d < distance) distance = d, best = 0.5 * (p + z);
    }
  }
  return best;
}

std::string complex_text(std::complex<double> z) {
  if (std::abs(z.imag()) <= 1e-12 * std::abs(z.real())) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g}{:+.6g}j", z.real(), z.imag());
}

// p's coefficient of s^k, 0 outside its range.
double coefficient_of(const Polynomial& p, int k) { return k >= 0 && k <= p.size_minus_one() ? p.coefficient(k) : 0.0; }

}  // namespace

int minimum_controller_order(int plant_order, bool integral) { return plant_order - 1 + (integral ? 1 : 0); }

OutputFeedbackDesigner::OutputFeedbackDesigner(const TransferFunction& plant, const OutputFeedbackOptions& options)
    : plant_(plant), options_(options) {
  const Polynomial& a_p = plant_.denominator();
  const Polynomial& b_p = plant_.numerator();
  const int n = a_p.degree();
  if (!plant_.is_proper()) {
    throw InputError(fmt::format("plant is improper (numerator degree {} > denominator degree {})", b_p.degree(), n));
  }
  if (n < 1) throw InputError("plant has order 0: there is no dynamics to control");
  if (b_p.is_zero()) throw InputError("plant is zero");
  const int minimum = minimum_controller_order(n, options.integral);
  const int m = options.controller_order < 0 ? minimum : options.controller_order;
  if (m < minimum) {
    throw InputError(fmt::format(
        "controller_order = {}: a controller of order {} has {} free coefficients, the characteristic polynomial of a "
        "plant of order {} then has {}; the equation A_c A_p + B_c B_p = P is solvable for every target only from "
        "order {}{}",
        m, m, 2 * m + 2 - (options.integral ? 1 : 0), n, n + m + 1, minimum, options.integral ? " (integral action)" : ""));
  }
  if (m > minimum + 1) {
    throw InputError(fmt::format(
        "controller_order = {}: leaves {} coefficients of a strictly proper controller free that the target does not fix; use {} "
        "(proper) or {} (strictly proper){}",
        m, m - minimum - 1, minimum, minimum + 1, options.integral ? " with integral action" : ""));
  }
  n_ = n;
  m_ = m;
  strictly_proper_ = m == minimum + 1;
  if (b_p.coefficient(0) == 0.0) {
    throw InputError("plant has a zero at s = 0 (B_p(0) = 0): no reference gain gives unit DC gain");
  }

  // Unknowns: a_c0..a_cm, then b_c0..b_cm; a_c0 is dropped with integral action and b_cm
  // for a strictly proper controller.
  for (int i = options.integral ? 1 : 0; i <= m; ++i) unknowns_.push_back({false, i});
  for (int i = 0; i <= (strictly_proper_ ? m - 1 : m); ++i) unknowns_.push_back({true, i});
  const int rows = n + m + 1;
  const int cols = static_cast<int>(unknowns_.size());
  if (rows != cols) throw std::logic_error("design_output_feedback: the equation is not square");
  Eigen::MatrixXd sylvester = Eigen::MatrixXd::Zero(rows, cols);
  for (int j = 0; j < cols; ++j) {
    const Polynomial& factor = unknowns_[static_cast<std::size_t>(j)].numerator ? b_p : a_p;
    for (int k = 0; k < rows; ++k) sylvester(k, j) = coefficient_of(factor, k - unknowns_[static_cast<std::size_t>(j)].power);
  }
  // Rows scaled by their largest entry, then columns to unit norm: the coefficients of a
  // CRA target span many decades.
  row_scale_.resize(rows);
  col_scale_.resize(cols);
  // Powers of two, so that the scaled system is the same system exactly.
  const auto power_of_two_inverse = [](double x) { return x > 0.0 ? std::ldexp(1.0, -std::ilogb(x)) : 1.0; };
  for (int k = 0; k < rows; ++k) row_scale_(k) = power_of_two_inverse(sylvester.row(k).cwiseAbs().maxCoeff());
  scaled_ = row_scale_.asDiagonal() * sylvester;
  for (int j = 0; j < cols; ++j) col_scale_(j) = power_of_two_inverse(scaled_.col(j).norm());
  scaled_ = scaled_ * col_scale_.asDiagonal();
  // The pivoted QR reveals the rank: |r_nn| / |r_11| estimates the reciprocal condition
  // number (an SVD would cost most of a point).
  qr_.compute(scaled_);
  const auto r_diagonal = qr_.matrixQR().diagonal().cwiseAbs();
  rcond_ = r_diagonal.minCoeff() / r_diagonal.maxCoeff();
  if (!(rcond_ > options.common_factor_rcond)) {
    const std::complex<double> root = closest_common_root(a_p, b_p);
    throw InputError(fmt::format(
        "plant numerator and denominator have a common factor (Sylvester matrix reciprocal condition {:.3g}){}: "
        "the cancelled mode cannot be moved by any controller; remove the factor from the plant",
        rcond_, std::isnan(root.real()) ? "" : fmt::format(", a shared root near s = {}", complex_text(root))));
  }
}

OutputFeedbackDesign OutputFeedbackDesigner::design(const Polynomial& target) const {
  const Polynomial& a_p = plant_.denominator();
  const Polynomial& b_p = plant_.numerator();
  const int n = n_, m = m_;
  if (target.degree() != n + m) {
    throw InputError(fmt::format("target polynomial has degree {}; a plant of order {} with a controller of order {} "
                                 "has a closed loop of order {}",
                                 target.degree(), n, m, n + m));
  }
  const int rows = n + m + 1;
  const int cols = static_cast<int>(unknowns_.size());
  Eigen::VectorXd rhs(rows);
  for (int k = 0; k < rows; ++k) rhs(k) = coefficient_of(target, k);
  const Eigen::VectorXd scaled_rhs = row_scale_.asDiagonal() * rhs;
  Eigen::VectorXd y = qr_.solve(scaled_rhs);
  // Iterative refinement with the residual in long double: each step gains what the
  // conditioning allows, up to the double rounding of the solution (a CRA target of
  // order 11 has coefficients over many decades, and each is wanted to ~1e-12 relative).
  // A correction below the rounding of every entry it corrects ends it: a further step
  // could only move last bits.
  Eigen::VectorXd residual(rows), correction(rows);
  for (int step = 0; step < 3; ++step) {
    for (int k = 0; k < rows; ++k) {
      long double r = static_cast<long double>(scaled_rhs(k));
      for (int j = 0; j < cols; ++j) r -= static_cast<long double>(scaled_(k, j)) * static_cast<long double>(y(j));
      residual(k) = static_cast<double>(r);
    }
    correction = qr_.solve(residual);
    y += correction;
    if ((correction.array().abs() <= std::numeric_limits<double>::epsilon() * y.array().abs()).all()) break;
  }
  const Eigen::VectorXd x = col_scale_.asDiagonal() * y;

  std::vector<double> a_c(static_cast<std::size_t>(m + 1), 0.0), b_c(static_cast<std::size_t>(m + 1), 0.0);
  for (int j = 0; j < cols; ++j) {
    const Unknown& u = unknowns_[static_cast<std::size_t>(j)];
    (u.numerator ? b_c : a_c)[static_cast<std::size_t>(u.power)] = x(j);
  }
  for (double c : a_c) {
    if (!std::isfinite(c)) throw InputError("the Diophantine equation gave non-finite controller coefficients");
  }
  for (double c : b_c) {
    if (!std::isfinite(c)) throw InputError("the Diophantine equation gave non-finite controller coefficients");
  }
  Polynomial denominator(a_c), numerator(b_c);
  if (denominator.degree() != m || denominator.is_zero()) {
    throw InputError(fmt::format("the controller's denominator lost its s^{} term (the target's leading coefficient "
                                 "against the plant's is degenerate)",
                                 m));
  }
  OutputFeedbackDesign design;
  // A_c A_p + B_c B_p accumulated in long double: its terms may be far larger than the
  // coefficient they cancel to.
  std::vector<long double> sum(static_cast<std::size_t>(rows), 0.0L);
  for (int i = 0; i <= m; ++i) {
    for (int k = 0; k + i < rows; ++k) {
      sum[static_cast<std::size_t>(i + k)] +=
          static_cast<long double>(a_c[static_cast<std::size_t>(i)]) * coefficient_of(a_p, k) +
          static_cast<long double>(b_c[static_cast<std::size_t>(i)]) * coefficient_of(b_p, k);
    }
  }
  std::vector<double> characteristic(sum.size());
  for (std::size_t k = 0; k < sum.size(); ++k) characteristic[k] = static_cast<double>(sum[k]);
  design.characteristic = Polynomial(std::move(characteristic)).trimmed();
  design.controller = TransferFunction(std::move(numerator), std::move(denominator));
  design.reference_gain = target.coefficient(0) / b_p.coefficient(0);
  design.controller_order = m;
  design.strictly_proper = strictly_proper_;
  design.sylvester_rcond = rcond_;
  design.max_coefficient_error = max_relative_coefficient_error(design.characteristic, target);
  return design;
}

OutputFeedbackDesign design_output_feedback(const TransferFunction& plant, const Polynomial& target,
                                            const OutputFeedbackOptions& options) {
  return OutputFeedbackDesigner(plant, options).design(target);
}

}  // namespace ctrlsweep
