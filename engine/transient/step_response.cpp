#include "engine/transient/step_response.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {
void require_stable_poles(std::span<const std::complex<double>> poles) {
  for (const auto& p : poles) {
    if (!(p.real() < 0.0) || !std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw InputError(fmt::format("system is not asymptotically stable: pole {:.6g}{:+.6g}j has "
                                   "non-negative real part, so the step response does not settle",
                                   p.real(), p.imag()));
    }
  }
}

bool partial_fractions_apply(const TransferFunction& tf, std::span<const std::complex<double>> poles) {
  const int n = tf.denominator().degree();
  const int m = tf.numerator().is_zero() ? 0 : tf.numerator().degree();
  if (m > n) throw InputError("step response needs a proper transfer function");
  if (n < 1 || static_cast<int>(poles.size()) != n) return false;
  require_stable_poles(poles);
  return true;
}

namespace {

// next = Phi x + Gamma (column-major Phi, n x n). A plain loop: for the state sizes of this
// engine (n <= ~20) Eigen's general GEMV dispatch costs several times the arithmetic.
void affine_step(const Eigen::MatrixXd& phi, const Eigen::VectorXd& gamma, const double* x,
                 double* next) {
  const Eigen::Index n = phi.rows();
  const double* column = phi.data();
  for (Eigen::Index i = 0; i < n; ++i) next[i] = gamma[i];
  for (Eigen::Index j = 0; j < n; ++j, column += n) {
    const double xj = x[j];
    for (Eigen::Index i = 0; i < n; ++i) next[i] += column[i] * xj;
  }
}

}  // namespace

StepResponse StepResponse::simulate(const StateSpace& system, const StepResponseOptions& options) {
  return simulate(system, system.poles(), options);
}

StepResponse StepResponse::simulate(const StateSpace& system,
                                    const std::vector<std::complex<double>>& poles,
                                    const StepResponseOptions& options) {
  if (system.inputs() != 1) {
    throw InputError(fmt::format("step response needs a single-input system, got {} inputs",
                                 system.inputs()));
  }
  if (system.states() == 0) throw InputError("step response needs a system with at least one pole");
  if (options.primary_output < 0 || options.primary_output >= system.outputs()) {
    throw InputError(fmt::format("primary output {} out of range", options.primary_output));
  }
  require_stable_poles(poles);

  StepResponse r;
  r.poles_ = poles;
  const StateSpace balanced = system.balanced();
  r.a_ = balanced.a();
  r.b_ = balanced.b();
  r.c_ = balanced.c();
  r.d_ = balanced.d();
  const int n = system.states();

  double slowest = std::numeric_limits<double>::infinity();
  double fastest = 0.0;
  for (const auto& p : poles) {
    slowest = std::min(slowest, -p.real());
    fastest = std::max(fastest, std::abs(p));
  }
  if (std::isfinite(options.fastest_zero)) fastest = std::max(fastest, options.fastest_zero);
  const double initial_horizon =
      options.horizon > 0.0 ? options.horizon : options.horizon_factor / slowest;
  double h = std::min(initial_horizon / options.min_samples, options.resolution / fastest);
  if (options.max_initial_samples > 0 && initial_horizon / h > options.max_initial_samples) {
    h = initial_horizon / options.max_initial_samples;  // samples only: events between them may be missed
  }
  if (!(initial_horizon / h < options.max_hold_samples)) {
    throw std::runtime_error(fmt::format(
        "step response needs more than {} samples: {:.6g} s at steps of {:.3g} s (poles from {:.3g} to {:.3g} rad/s)",
        options.max_hold_samples, initial_horizon, h, slowest, fastest));
  }
  int initial_samples = static_cast<int>(std::ceil(initial_horizon / h - 1e-9));
  if (options.horizon > 0.0) h = options.horizon / initial_samples;  // land exactly on the horizon
  r.step_ = h;

  // Ladder: M(h / 2^J) from the Pade-based exponential, then squared up to M(h).
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
  augmented.topLeftCorner(n, n) = r.a_;
  augmented.topRightCorner(n, 1) = r.b_;
  Eigen::MatrixXd m = (augmented * std::ldexp(h, -kLadderDepth)).exp();
  for (int level = kLadderDepth; level >= 0; --level) {
    r.ladder_phi_[level] = m.topLeftCorner(n, n);
    r.ladder_gamma_[level] = m.topRightCorner(n, 1);
    if (level > 0) {
      // Coefficient-wise product: Eigen's blocked GEMM costs more than it saves at n <= 10.
      Eigen::MatrixXd squared = m.lazyProduct(m);
      m.swap(squared);
    }
  }
  r.phi_ = r.ladder_phi_[0];
  r.gamma_ = r.ladder_gamma_[0];

  const Eigen::VectorXd steady_state = -Eigen::PartialPivLU<Eigen::MatrixXd>(r.a_).solve(r.b_);
  r.final_values_ = r.c_ * steady_state + r.d_.col(0);

  r.states_ = Eigen::MatrixXd::Zero(n, 1);
  r.advance_to(initial_samples + 1);
  if (options.horizon > 0.0) return r;

  // Extend until the primary output has settled tightly over the last eighth.
  const Eigen::RowVectorXd c = r.c_.row(options.primary_output);
  const double d = r.d_(options.primary_output, 0);
  const double y_final = r.final_values_(options.primary_output);
  for (;;) {
    const Eigen::VectorXd error = (c * r.states_).transpose().array() + (d - y_final);
    const double max_error = error.cwiseAbs().maxCoeff();
    const double scale = std::abs(y_final) > 0.0 ? std::min(std::abs(y_final), max_error) : max_error;
    const int total = r.samples();
    const int tail_start = std::max(0, std::min(total - 16, (7 * total) / 8));
    const double tail_error = error.tail(total - tail_start).cwiseAbs().maxCoeff();
    if (tail_error <= options.settled_fraction * scale || scale == 0.0) break;
    if (total >= options.max_hold_samples) {
      throw std::runtime_error(fmt::format(
          "step response did not settle within {} samples (horizon {:.6g} s)", total, r.horizon()));
    }
    r.advance_to(std::min(options.max_hold_samples, total + total / 2));
  }
  return r;
}

void StepResponse::advance_to(int total_samples) {
  const int old_total = samples();
  if (total_samples <= old_total) return;
  states_.conservativeResize(Eigen::NoChange, total_samples);
  for (int k = old_total; k < total_samples; ++k) {
    affine_step(phi_, gamma_, states_.col(k - 1).data(), states_.col(k).data());
  }
}

void StepResponse::apply_ladder(int level, Eigen::VectorXd& x, Eigen::VectorXd& scratch) const {
  affine_step(ladder_phi_[level], ladder_gamma_[level], x.data(), scratch.data());
  x.swap(scratch);
}

LinearSignal StepResponse::output_signal(int output) const {
  return LinearSignal{c_.row(output), d_(output, 0)};
}

LinearSignal StepResponse::derivative(const LinearSignal& signal) const {
  // d/dt (r x + r0) = r (A x + B u) with u = 1.
  return LinearSignal{signal.row * a_, (signal.row * b_)(0, 0)};
}

double StepResponse::value(const LinearSignal& signal, int k) const {
  return signal.row.dot(states_.col(k)) + signal.offset;
}

Eigen::VectorXd StepResponse::state_at(double t) const {
  const int last = samples() - 1;
  if (!(t > 0.0)) return states_.col(0);
  if (t >= horizon()) return states_.col(last);
  const int k = std::min(last - 1, static_cast<int>(std::floor(t / step_)));
  double fraction = (t - time(k)) / step_;
  if (fraction >= 1.0) return states_.col(k + 1);
  Eigen::VectorXd x = states_.col(k);
  Eigen::VectorXd scratch(x.size());
  for (int level = 1; level <= kLadderDepth; ++level) {
    fraction *= 2.0;
    if (fraction >= 1.0) {
      apply_ladder(level, x, scratch);
      fraction -= 1.0;
    }
  }
  // The rest, below h / 2^J: x(t + r) = x + sum_{k >= 1} r^k / k! A^{k-1} (A x + B), summed
  // until a term no longer changes x (each term is at most half the one before while
  // ||A r|| <= 1/2, so the tail is below the last term: exact to rounding, not a series
  // cut at a fixed order whose error grows with |p| h); where ||A r|| is larger, the
  // exponential itself.
  const double residual = fraction * std::ldexp(step_, -kLadderDepth);
  if (residual > 0.0) {
    const Eigen::Index n = a_.rows();
    if (a_.cwiseAbs().rowwise().sum().maxCoeff() * residual <= 0.5) {
      Eigen::VectorXd term = b_.col(0);
      term.noalias() += a_ * x;
      term *= residual;
      Eigen::VectorXd sum = term;
      for (int order = 2; order <= 60; ++order) {
        scratch.noalias() = a_ * term;
        term = scratch * (residual / order);
        sum += term;
        // A term below half an ulp of every component no longer changes the state.
        if ((term.array().abs() <= 0x1p-54 * (x + sum).array().abs()).all()) break;
      }
      x += sum;
    } else {
      Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + 1, n + 1);
      augmented.topLeftCorner(n, n) = a_ * residual;
      augmented.topRightCorner(n, 1) = b_ * residual;
      const Eigen::MatrixXd m = augmented.exp();
      scratch.noalias() = m.topLeftCorner(n, n) * x;
      x = scratch + m.topRightCorner(n, 1);
    }
  }
  return x;
}

double StepResponse::value_at(const LinearSignal& signal, double t) const {
  return signal.row.dot(state_at(t)) + signal.offset;
}

Eigen::VectorXd StepResponse::sampled(const LinearSignal& signal) const {
  Eigen::VectorXd values = (signal.row * states_).transpose();
  values.array() += signal.offset;
  return values;
}

}  // namespace ctrlsweep
