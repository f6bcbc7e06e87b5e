// Exact run of a linear time-invariant disturbance loop (integrator auto/exact).
//
// X' = M X (LinearForm) is sampled with Phi(h) = expm(M h). The quadratic integrals are
// exact too: over one step, int e^2 = X_k^T W X_k with W = int_0^h e^{M^T s} e^T e e^{M s} ds,
// from Van Loan's block exponential expm([[-M^T, e^T e], [0, M]] h0) = [[., F12], [0, Phi]],
// W(h0) = Phi^T F12, at h0 = h / 2^k with ||M|| h0 <= 1, then doubled up by
// W(2h) = W(h) + Phi(h)^T W(h) Phi(h): the -M^T block grows like e^{|lambda| h}, which on a
// stiff loop (kp = -100: lambda ~ -1e4) would wipe W out by cancellation at the full step.
// Likewise for c^2. int |e| (not smooth at the zero crossings of e) uses 3-point
// Gauss-Legendre per step on the exact e.
#include <chrono>
#include <cmath>
#include <algorithm>
#include <limits>

#include <unsupported/Eigen/MatrixFunctions>

#include "engine/disturbance/run_recorder.hpp"
#include "engine/numerics/balancing.hpp"

namespace ctrlsweep::disturbance::detail {
namespace {

struct StepOperators {
  Eigen::MatrixXd phi, ise, effort;
  Eigen::MatrixXd error_at_nodes;  // row i: c_e Phi at Gauss node i (e there = row . X_k)
  double h = 0.0;

  StepOperators(const LinearForm& f, double step) : h(step) {
    const auto n = f.m.rows();
    const double norm = f.m.cwiseAbs().colwise().sum().maxCoeff();
    const int doublings = std::max(0, static_cast<int>(std::ceil(std::log2(std::max(norm * step, 1.0)))));
    const double small_step = std::ldexp(step, -doublings);
    const auto gramian = [&](const Eigen::RowVectorXd& row) {
      Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      block.topLeftCorner(n, n) = -f.m.transpose();
      block.topRightCorner(n, n) = row.transpose() * row;
      block.bottomRightCorner(n, n) = f.m;
      const Eigen::MatrixXd e = (block * small_step).exp();
      Eigen::MatrixXd p = e.bottomRightCorner(n, n);
      Eigen::MatrixXd w = p.transpose() * e.topRightCorner(n, n);
      for (int i = 0; i < doublings; ++i) {
        w += p.transpose() * w * p;
        p = p * p;
      }
      w = 0.5 * (w + w.transpose());  // symmetric by construction; remove rounding asymmetry
      return w;
    };
    phi = (f.m * step).exp();
    ise = gramian(f.e);
    effort = gramian(f.c);
    error_at_nodes.resize(3, n);
    for (int i = 0; i < 3; ++i) error_at_nodes.row(i) = f.e * (f.m * (kGaussNodes[i] * step)).exp();
  }
};

}  // namespace

LoopSignals signals_of(const LinearForm& f, const Eigen::VectorXd& x, double q) {
  LoopSignals s;
  s.y = f.y.dot(x);
  s.e = f.e.dot(x);
  s.v = f.v.dot(x);
  s.c = f.c.dot(x);
  s.u = f.u.dot(x);
  if (q != 0.0) {
    s.c += q * f.periodic_c.dot(x);
    s.u += q * f.periodic_u.dot(x);
  }
  s.d = f.d.dot(x);
  s.w_hat = f.w_hat;
  return s;
}

// X = D X' with D diagonal (powers of two) balancing M: M' = D^{-1} M D, each output row
// r' = r D, X'(0) = D^{-1} X(0). The same loop exactly; but a plant's gain sits in its
// canonical realization's C, so the feedback couples states whose scales differ by that
// gain (1e15 for 1e6/(s (s + 12.5)) times a resonance at 2.5e4 rad/s), which the
// exponential cannot resolve unbalanced (its Phi came out non-finite). The periodic part
// q(t) column row transforms alike (column D^{-1}, row D).
LinearForm balanced(LinearForm f) {
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(f.m.rows());
  balance_by_powers_of_two(f.m, &scale);
  for (Eigen::RowVectorXd* row : {&f.y, &f.e, &f.v, &f.c, &f.u, &f.d, &f.periodic_c, &f.periodic_u}) {
    *row = row->cwiseProduct(scale.transpose());
  }
  f.initial = f.initial.cwiseQuotient(scale);
  f.periodic_column = f.periodic_column.cwiseQuotient(scale);
  return f;
}

SimulationResult run_exact(const ClosedLoopModel& model, const SimulationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const RunPlan plan = make_run_plan(model, options);
  SimulationResult result;
  const LinearForm form = balanced(model.linear_form());
  MetricsRecorder recorder(model, options, plan, result);
  const long first = plan.first_positive();
  const StepOperators regular(form, plan.dt);
  const double first_step = plan.time(first);
  const bool irregular = std::abs(first_step - plan.dt) > 1e-12 * plan.dt;
  const StepOperators lead = irregular ? StepOperators(form, first_step) : regular;

  Eigen::VectorXd x = form.initial, next(x.size()), weighted(x.size());
  Eigen::Vector3d node_errors;
  double ise = 0.0, iae = 0.0, effort = 0.0, window_ise = 0.0, window_effort = 0.0;
  LoopSignals last = signals_of(form, x, 0.0);
  long steps = 0;
  if (recorder.record(0.0, last, true)) {
    for (long j = first; j <= plan.grid_points; ++j) {
      const StepOperators& op = j == first ? lead : regular;
      weighted.noalias() = op.ise * x;
      const double step_ise = x.dot(weighted);
      weighted.noalias() = op.effort * x;
      const double step_effort = x.dot(weighted);
      ise += step_ise;
      effort += step_effort;
      if (j > plan.window_index) {  // the step ending at t_j lies inside the window
        window_ise += step_ise;
        window_effort += step_effort;
      }
      double abs_e = 0.0;
      node_errors.noalias() = op.error_at_nodes * x;
      for (int i = 0; i < 3; ++i) abs_e += kGaussWeights[i] * std::abs(node_errors(i));
      iae += abs_e * op.h;
      next.noalias() = op.phi * x;
      x.swap(next);
      ++steps;
      last = signals_of(form, x, 0.0);
      if (!recorder.record(plan.time(j), last, std::isfinite(ise))) break;
      if (j == plan.window_index) recorder.mark_window(ise, effort);
    }
  }
  recorder.set_window_integrals(window_ise, window_effort);
  finish_exact_run(recorder, result, start, steps, ise, iae, effort, last);
  return result;
}

void finish_exact_run(MetricsRecorder& recorder, SimulationResult& result, std::chrono::steady_clock::time_point start,
                      long steps, double ise, double iae, double effort, const LoopSignals& last) {
  result.stats.steps = steps;
  result.stats.rhs_evaluations = 0;
  result.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  recorder.finish(ise, iae, effort, last);
}

}  // namespace ctrlsweep::disturbance::detail
