#include "engine/controller/state_feedback.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/numerics/hessenberg_eigenvalues.hpp"

namespace ctrlsweep {
namespace {

// det(sI - M), monic, from the eigenvalues of M (conjugate pairs to real quadratics).
Polynomial characteristic_polynomial(const Eigen::MatrixXd& m) { return Polynomial::from_roots(general_eigenvalues(m)); }

}  // namespace

Polynomial markov_numerator(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& c,
                            const Polynomial& a_p) {
  const int n = static_cast<int>(a.rows());
  std::vector<double> h(static_cast<std::size_t>(n));
  Eigen::VectorXd v = b.col(0);
  for (int k = 0; k < n; ++k) {
    h[static_cast<std::size_t>(k)] = (c.row(0) * v)(0, 0);
    v = a * v;
  }
  std::vector<double> numerator(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int i = 0; i <= j; ++i) sum += a_p.coefficient(n - i) * h[static_cast<std::size_t>(j - i)];
    numerator[static_cast<std::size_t>(n - 1 - j)] = sum;
  }
  return Polynomial(numerator).trimmed();
}

double max_relative_coefficient_error(const Polynomial& p, const Polynomial& q) {
  double error = 0.0;
  for (int i = 0; i <= std::max(p.size_minus_one(), q.size_minus_one()); ++i) {
    const double pi = i <= p.size_minus_one() ? p.coefficient(i) : 0.0;
    const double qi = i <= q.size_minus_one() ? q.coefficient(i) : 0.0;
    if (qi != 0.0) error = std::max(error, std::abs(pi - qi) / std::abs(qi));
    else if (pi != 0.0) error = std::max(error, std::abs(pi) / std::max(1.0, std::abs(q.leading_coefficient())));
  }
  return error;
}

StateFeedbackDesigner::StateFeedbackDesigner(const StateSpace& plant, const PolePlacementOptions& options)
    : plant_(plant), options_(options), placement_(checked_pair(plant), plant.b(), options) {
  plant_characteristic_ = characteristic_polynomial(plant.a());
  plant_numerator_ = markov_numerator(plant.a(), plant.b(), plant.c(), plant_characteristic_);
}

const Eigen::MatrixXd& StateFeedbackDesigner::checked_pair(const StateSpace& plant) {
  if (plant.inputs() != 1 || plant.outputs() != 1) {
    throw InputError(fmt::format("state feedback needs a single-input single-output plant ({} inputs, {} outputs)",
                                 plant.inputs(), plant.outputs()));
  }
  if (plant.d()(0, 0) != 0.0) {
    throw InputError(fmt::format("state feedback needs D = 0 (a strictly proper plant); D = {}", plant.d()(0, 0)));
  }
  return plant.a();
}

StateFeedbackDesign StateFeedbackDesigner::design(const Polynomial& target) const {
  const StateSpace& plant = plant_;
  if (target.degree() != plant.states()) {
    throw InputError(fmt::format("target polynomial has degree {}; state feedback on {} states places {} poles",
                                 target.degree(), plant.states(), plant.states()));
  }
  StateFeedbackDesign design;
  const Polynomial monic_target = target.monic();
  // The target as given: Ackermann makes it monic itself (once; twice may move an ulp).
  design.placement = placement_.place(target);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(design.placement.closed_loop);
  // Solved as a matrix right-hand side, as the Pendubot always did: Eigen's vector and
  // matrix triangular solves round differently, and its reference gains stay bit for bit.
  const Eigen::MatrixXd v = lu.solve(plant.b());
  const double dc = (plant.c() * v)(0, 0);  // C (A - BK)^{-1} B
  // Zero within the rounding of its own sum: a plant zero at s = 0, which feedback keeps.
  const double scale = (plant.c().cwiseAbs() * v.cwiseAbs())(0, 0);
  if (!(std::abs(dc) > 64.0 * std::numeric_limits<double>::epsilon() * scale) || !std::isfinite(dc)) {
    throw InputError("reference gain undefined: the plant has zero DC gain from u to y (a zero at s = 0)");
  }
  design.reference_gain = -1.0 / dc;
  design.plant_characteristic = plant_characteristic_;
  design.plant_numerator = plant_numerator_;
  design.characteristic = Polynomial::from_roots(design.placement.poles);
  design.max_coefficient_error = max_relative_coefficient_error(design.characteristic, monic_target);
  design.open_loop = TransferFunction(
      markov_numerator(plant.a(), plant.b(), design.placement.gain, design.plant_characteristic),
      design.plant_characteristic);
  return design;
}

StateFeedbackDesign design_state_feedback(const StateSpace& plant, const Polynomial& target,
                                          const PolePlacementOptions& options) {
  return StateFeedbackDesigner(plant, options).design(target);
}

}  // namespace ctrlsweep
