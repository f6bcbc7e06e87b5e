#pragma once
// ClosedLoopModel: the disturbance loop with one cancellation method, assembled into a
// single first-order ODE x' = f(t, x) for SUNDIALS. Immutable after construction, so one
// model may be shared by threads; the solver workspace is per thread.
//
// State layout: [plant | controller | method states | integrals], where the integrals are
//   int e^2 and int c^2 (ISE and the effort), carried as ODE states with an infinite
//   absolute tolerance so they never drive the step size. int |e| is not a state: its kink
//   at every zero crossing of e would make the right-hand side non-smooth (explicit RK
//   then fails its error test); the simulation integrates it by Gauss-Legendre on the
//   solver's interpolated solution instead.
// signals(t, x) is the single definition of e, v, c, u, y, d and w_hat used by the
// right-hand side, the metrics and the trace.

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "engine/disturbance/cancellation_method.hpp"
#include "engine/disturbance/disturbance_profile.hpp"
#include "engine/disturbance/feedback_loop.hpp"

namespace ctrlsweep::disturbance {

// x' = A x + B u, y = C x + D u with dense row-major A; sized for tiny SISO blocks.
struct SisoRealization {
  int n = 0;
  std::vector<double> a, b, c;
  double d = 0.0;
  static SisoRealization from(const TransferFunction& tf);  // InputError if improper
  double output(const double* x, double u) const;
  void derivative(const double* x, double u, double* dx) const;
};

struct LoopSignals {
  double y = 0.0, e = 0.0, v = 0.0, c = 0.0, u = 0.0, d = 0.0;
  double w_hat = 0.0;  // the method's frequency estimate (w0 for non-adaptive methods)
};

// The loop as X' = M(t) X for a linear configuration, with the disturbance as an
// oscillator: X = [model states (no integrals) | cos phi | sin phi | 1], the last a
// constant state carrying the reference. Each signal is a row: signal = row . X.
// Time-invariant loops have M(t) = m. The dithered DIDF is linear time-periodic: with
// q(t) = cos(periodic_frequency t + periodic_phase) (the dither's square, 2 x2^2 = l^2 (1 -
// q), at twice the dither frequency),
//   M(t) = m + q(t) periodic_column periodic_u,   c(t) = (c + q(t) periodic_c) . X,
//   u(t) = (u + q(t) periodic_u) . X
// (the varying part of u drives the plant through its input column); periodic_frequency
// is 0 for a time-invariant loop.
struct LinearForm {
  Eigen::MatrixXd m;
  Eigen::VectorXd initial;
  Eigen::RowVectorXd y, e, v, c, u, d;
  double periodic_frequency = 0.0, periodic_phase = 0.0;
  Eigen::VectorXd periodic_column;
  Eigen::RowVectorXd periodic_c, periodic_u;
  double w_hat = 0.0;  // the method's (constant) frequency estimate
};

struct Experiment {
  FeedbackLoop loop;
  DisturbanceSignal disturbance;
  double reference = 0.0;  // step reference amplitude r (0 = none)
  CancellationSettings settings;
};

class ClosedLoopModel {
 public:
  // Resolves the defaults of `settings` (NaN fields). Throws InputError on bad values.
  explicit ClosedLoopModel(Experiment experiment);

  int size() const { return size_; }
  int integrals_offset() const { return integrals_; }
  const Experiment& experiment() const { return experiment_; }
  const CancellationSettings& settings() const { return settings_; }  // defaults resolved
  std::complex<double> cancellation_response(double w) const;         // P(jw)

  // True at a constant disturbance frequency for method none, didf_averaged, afc_known
  // and afc_fixed (the two AFCs in the rotating frame of their regressor, where their
  // parameter update is time-invariant: docs/methods.md).
  bool is_linear_time_invariant() const;
  // True for the dithered didf at a constant disturbance frequency: linear, with the
  // period of the dither's square.
  bool is_linear_time_periodic() const;
  LinearForm linear_form() const;  // requires one of the two

  std::vector<double> initial_state() const;
  LoopSignals signals(double t, const double* x) const;
  void rhs(double t, const double* x, double* dx) const;

 private:
  // theta' = -g G(w)^T [cos phase, sin phase] e, written into dtheta[0..1].
  void afc_update(double phase, double w, double gain, double e, double* dtheta) const;

  Experiment experiment_;
  CancellationSettings settings_;
  SisoRealization plant_, controller_, path_copy_;
  Polynomial path_num_, path_den_;
  int plant_at_ = 0, controller_at_ = 0, method_at_ = 0, integrals_ = 0, size_ = 0;
  double shifter_pole_ = 0.0, shifter_gain_ = 1.0;  // H = gain (x1 - pole z)
};

}  // namespace ctrlsweep::disturbance
