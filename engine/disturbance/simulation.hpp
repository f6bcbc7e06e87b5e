#pragma once
// Simulation of a ClosedLoopModel with the engine's Dormand-Prince 5(4) (dopri5), with
// SUNDIALS (CVODE Adams or BDF, or ARKODE explicit Runge-Kutta) or, for linear
// time-invariant loops, exactly, and the disturbance metrics, computed on the fly:
//   residual_amplitude  sqrt(2) RMS(e) over the window: the largest whole number of
//                       periods at the mean w_d that fits in the last window_fraction of
//                       the horizon (a pure sinusoid gives exactly its amplitude)
//   baseline_amplitude  A_d |P(j w_mean)|, the uncompensated steady state, analytic
//   attenuation_db      20 log10(residual / baseline)
//   peak_error, ise, iae, effort_rms (RMS of c over the window)
//   convergence_time    first t after which the one-period envelope of |e| stays below
//                       max(2 residual, 0.05 baseline) (NaN if it never does)
//   w_hat_final, freq_error (adaptive methods; NaN otherwise)
// The integrals are ODE states; e is sampled on a grid of samples_per_period points per
// mean period (aligned to end at the horizon) for the peak, envelope and trace. No dense
// trajectory is kept unless a trace is requested.
//
// SolverWorkspace holds the SUNDIALS context, vectors and integrator memory (and the
// dopri5 buffers) of one thread and reuses them between runs (CVodeReInit / ERKStepReInit; stop time set every
// run). Not copyable (owns C resources), movable; one workspace per thread.

#include <atomic>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/disturbance/closed_loop_model.hpp"

namespace ctrlsweep::disturbance {

// auto: exact for linear time-invariant loops (method none or didf_averaged at a constant
// disturbance frequency: exact zero-order-hold discretisation with the disturbance as an
// oscillator state), dopri5 otherwise (the engine's own Dormand-Prince 5(4) with dense
// output: measured 3-5x faster per run than ARKODE's ERK with the same table and than
// CVODE Adams on these non-stiff loops, bench_disturbance). exact: insist on the exact
// path. adams, bdf (CVODE) and erk (ARKODE) stay available as the SUNDIALS references.
enum class Integrator { kAuto, kExact, kAdams, kBdf, kErk, kDopri5 };
Integrator parse_integrator(std::string_view name);  // auto | exact | adams | bdf | erk | dopri5
std::string_view to_string(Integrator integrator);

enum class RunStatus { kOk, kDiverged, kSolverError, kNonfinite, kUnstableNominal, kInterrupted };
std::string_view to_string(RunStatus status);

// The most envelope samples one run records (16 bytes each); a run that would need more
// fails with InputError before it starts.
inline constexpr double kMaxGridPointsPerRun = 1e7;

struct SimulationOptions {
  double horizon = 1.0;
  double window_fraction = 0.3;
  int samples_per_period = 32;
  Integrator integrator = Integrator::kAuto;
  double rtol = 1e-6;
  double atol = 1e-9;
  long max_steps = 1'000'000;     // for the whole run
  double divergence_factor = 1e6;  // diverged when |e| > factor * (|A_d| + |r|)
  bool keep_trace = false;
  const std::atomic<bool>* cancel = nullptr;  // checked at every sample
};

struct DisturbanceMetrics {
  double residual_amplitude = 0.0;
  double baseline_amplitude = 0.0;
  double attenuation_db = 0.0;
  double peak_error = 0.0;
  double ise = 0.0;
  double iae = 0.0;
  double convergence_time = 0.0;
  double effort_rms = 0.0;
  double w_hat_final = 0.0;
  double freq_error = 0.0;
  double window_start = 0.0;
  double mean_frequency = 0.0;
};

struct SolverStatistics {
  long steps = 0;
  long rhs_evaluations = 0;
  double wall_seconds = 0.0;
};

struct TraceSample {
  double t, e, y, u, c, d, w_hat;
};

struct SimulationResult {
  RunStatus status = RunStatus::kOk;
  std::string message;  // reason when status != ok
  DisturbanceMetrics metrics;
  SolverStatistics stats;
  std::vector<TraceSample> trace;
};

class SolverWorkspace {
 public:
  SolverWorkspace();
  ~SolverWorkspace();
  SolverWorkspace(SolverWorkspace&&) noexcept;
  SolverWorkspace& operator=(SolverWorkspace&&) noexcept;
  SolverWorkspace(const SolverWorkspace&) = delete;
  SolverWorkspace& operator=(const SolverWorkspace&) = delete;

  // Throws InputError for options that cannot describe a run (horizon <= 0, a window
  // holding no whole period, bad tolerances). Failures during the run are statuses.
  SimulationResult run(const ClosedLoopModel& model, const SimulationOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctrlsweep::disturbance
