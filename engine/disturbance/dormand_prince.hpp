#pragma once
// DormandPrince54: the explicit Runge-Kutta pair of Dormand and Prince (order 5 with an
// embedded order-4 error estimate, FSAL) with Hairer's continuous extension of order 4,
// written for the small, non-stiff systems of the disturbance family (4-10 states).
//
// Why not ARKODE's ERK with the same table: on a 4-state loop SUNDIALS spends ~16k
// instructions per step, most of it in generic N_Vector operations and step
// bookkeeping, and it re-evaluates the right-hand side where FSAL would reuse it. This
// loop does the arithmetic of the tableau and nothing else (~1/4 of ARKODE's time per
// run on didf_ex1, bench_disturbance). ARKODE and CVODE remain the reference paths
// (integrator = erk | adams | bdf) and the tests hold this one against them.
//
// Error control as in Hairer, Norsett & Wanner's DOPRI5: the RMS over components of
// err_i / (atol_i + rtol max(|y_i|, |y_new_i|)) over the error-controlled components, PI
// step-size control (beta = 0.04,
// safety 0.9, factor in [0.2, 10]), the same automatic initial step. A component with an
// infinite atol does not drive the step (the integrals the metrics ride along).
//
// Usage: reset() at t0, then evaluate(t) for non-decreasing t <= the end time: the
// integrator steps until its last step covers t and writes the dense-output state there.
// Not thread-safe; reuse one per thread (buffers are kept between runs). Copyable.

#include <string>
#include <vector>

namespace ctrlsweep::disturbance {

// dx = f(t, x) for a system of `size` states; `context` is passed through.
struct OdeFunction {
  void (*call)(const void* context, double t, const double* x, double* dx) = nullptr;
  const void* context = nullptr;
  void operator()(double t, const double* x, double* dx) const { call(context, t, x, dx); }
};

struct DormandPrinceOptions {
  double rtol = 1e-6;
  std::vector<double> atol;  // per component; +inf: not error-controlled
  double end_time = 1.0;     // never steps past it
  long max_steps = 1'000'000;
};

class DormandPrince54 {
 public:
  enum class Status { kOk, kStepLimit, kStepTooSmall, kNonfinite };

  void reset(OdeFunction f, double t0, const std::vector<double>& x0, const DormandPrinceOptions& options);

  // Integrates until the current step covers t (t in [t_last_evaluated, end_time]) and
  // writes the interpolated state at t into x (size() values). kOk or why it stopped.
  Status evaluate(double t, double* x);

  int size() const { return size_; }
  long steps() const { return steps_; }
  long rhs_evaluations() const { return rhs_evaluations_; }
  double time() const { return t_; }  // end of the last accepted step

 private:
  Status step();
  double error_norm(const double* error, const double* y_old, const double* y_new) const;
  double initial_step() const;

  OdeFunction f_;
  DormandPrinceOptions options_;
  int size_ = 0, controlled_ = 0;  // controlled: components with a finite atol
  double t_ = 0.0, h_ = 0.0, t_previous_ = 0.0, previous_error_ = 1e-4;
  long steps_ = 0, rhs_evaluations_ = 0;
  bool rejected_last_ = false;
  // y: state at t_; k1..k7 stage derivatives (k1 = f(t_, y) by FSAL); dense: the five
  // continuous-extension coefficient vectors of the last step [t_previous_, t_].
  std::vector<double> y_, y_stage_, y_new_, k1_, k2_, k3_, k4_, k5_, k6_, k7_, error_;
  std::vector<double> dense_;
};

}  // namespace ctrlsweep::disturbance
