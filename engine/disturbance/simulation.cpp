#include "simulation.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "../input_error.hpp"

namespace ctrlsweep::disturbance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int model_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  static_cast<const ClosedLoopModel*>(user_data)->rhs(t, N_VGetArrayPointer(y),
                                                      N_VGetArrayPointer(ydot));
  return 0;
}

// SUNDIALS prints errors to stderr by default; keep the last one for the result instead.
void record_error(int, const char* module, const char* function, char* message, void* user_data) {
  *static_cast<std::string*>(user_data) = fmt::format("{}/{}: {}", module, function, message);
}

}  // namespace

Integrator parse_integrator(std::string_view name) {
  if (name == "adams") return Integrator::kAdams;
  if (name == "bdf") return Integrator::kBdf;
  if (name == "erk") return Integrator::kErk;
  throw InputError(fmt::format("unknown integrator '{}' (expected adams, bdf or erk)", name));
}

std::string_view to_string(Integrator integrator) {
  return integrator == Integrator::kAdams ? "adams" : integrator == Integrator::kBdf ? "bdf" : "erk";
}

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kSolverError: return "solver_error";
    case RunStatus::kNonfinite: return "nonfinite";
    case RunStatus::kUnstableNominal: return "unstable_nominal";
    case RunStatus::kInterrupted: return "interrupted";
  }
  return "ok";
}

struct SolverWorkspace::Impl {
  SUNContext context = nullptr;
  N_Vector state = nullptr, tolerances = nullptr;
  void* memory = nullptr;  // CVODE or ERKStep memory
  SUNNonlinearSolver nonlinear = nullptr;
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear = nullptr;
  Integrator kind = Integrator::kAdams;
  int size = -1;
  std::string last_error;

  Impl() {
    if (SUNContext_Create(nullptr, &context) != 0) throw std::runtime_error("SUNContext_Create failed");
  }
  ~Impl() {
    release();
    SUNContext_Free(&context);
  }

  void release() {
    if (memory != nullptr) {
      if (kind == Integrator::kErk) ERKStepFree(&memory);
      else CVodeFree(&memory);
    }
    if (nonlinear != nullptr) SUNNonlinSolFree(nonlinear);
    if (linear != nullptr) SUNLinSolFree(linear);
    if (jacobian != nullptr) SUNMatDestroy(jacobian);
    if (state != nullptr) N_VDestroy(state);
    if (tolerances != nullptr) N_VDestroy(tolerances);
    memory = nullptr;
    nonlinear = nullptr;
    linear = nullptr;
    jacobian = nullptr;
    state = tolerances = nullptr;
    size = -1;
  }

  void check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(fmt::format("{} failed ({}): {}", what, flag, last_error));
  }

  // Creates or re-initialises the integrator for this model at t = 0.
  void prepare(const ClosedLoopModel& model, const SimulationOptions& options) {
    const std::vector<double> initial = model.initial_state();
    if (size != model.size() || kind != options.integrator) {
      release();
      kind = options.integrator;
      size = model.size();
      state = N_VNew_Serial(size, context);
      tolerances = N_VNew_Serial(size, context);
      std::copy(initial.begin(), initial.end(), N_VGetArrayPointer(state));
      if (kind == Integrator::kErk) {
        memory = ERKStepCreate(model_rhs, 0.0, state, context);
        if (memory == nullptr) throw std::runtime_error("ERKStepCreate failed");
        check(ERKStepSetErrHandlerFn(memory, record_error, &last_error), "ERKStepSetErrHandlerFn");
        check(ERKStepSetTableNum(memory, ARKODE_VERNER_8_5_6), "ERKStepSetTableNum");
      } else {
        memory = CVodeCreate(kind == Integrator::kAdams ? CV_ADAMS : CV_BDF, context);
        if (memory == nullptr) throw std::runtime_error("CVodeCreate failed");
        check(CVodeSetErrHandlerFn(memory, record_error, &last_error), "CVodeSetErrHandlerFn");
        check(CVodeInit(memory, model_rhs, 0.0, state), "CVodeInit");
        if (kind == Integrator::kAdams) {
          nonlinear = SUNNonlinSol_FixedPoint(state, 0, context);
          check(CVodeSetNonlinearSolver(memory, nonlinear), "CVodeSetNonlinearSolver");
        } else {
          jacobian = SUNDenseMatrix(size, size, context);
          linear = SUNLinSol_Dense(state, jacobian, context);
          check(CVodeSetLinearSolver(memory, linear, jacobian), "CVodeSetLinearSolver");
        }
      }
    } else {
      std::copy(initial.begin(), initial.end(), N_VGetArrayPointer(state));
      if (kind == Integrator::kErk) check(ERKStepReInit(memory, model_rhs, 0.0, state), "ERKStepReInit");
      else check(CVodeReInit(memory, 0.0, state), "CVodeReInit");
    }
    // Integrals never drive the step: infinite absolute tolerance.
    double* atol = N_VGetArrayPointer(tolerances);
    for (int i = 0; i < size; ++i) atol[i] = i < model.integrals_offset() ? options.atol : 1e300;
    void* user = const_cast<ClosedLoopModel*>(&model);
    if (kind == Integrator::kErk) {
      check(ERKStepSVtolerances(memory, options.rtol, tolerances), "ERKStepSVtolerances");
      check(ERKStepSetUserData(memory, user), "ERKStepSetUserData");
      check(ERKStepSetMaxNumSteps(memory, options.max_steps), "ERKStepSetMaxNumSteps");
      check(ERKStepSetStopTime(memory, options.horizon), "ERKStepSetStopTime");
    } else {
      check(CVodeSVtolerances(memory, options.rtol, tolerances), "CVodeSVtolerances");
      check(CVodeSetUserData(memory, user), "CVodeSetUserData");
      check(CVodeSetMaxNumSteps(memory, options.max_steps), "CVodeSetMaxNumSteps");
      check(CVodeSetStopTime(memory, options.horizon), "CVodeSetStopTime");
    }
    last_error.clear();
  }

  int advance(double t_out, double* t_reached) {
    return kind == Integrator::kErk ? ERKStepEvolve(memory, t_out, state, t_reached, ARK_NORMAL)
                                    : CVode(memory, t_out, state, t_reached, CV_NORMAL);
  }

  SolverStatistics statistics() const {
    SolverStatistics s;
    if (kind == Integrator::kErk) {
      ERKStepGetNumSteps(memory, &s.steps);
      ERKStepGetNumRhsEvals(memory, &s.rhs_evaluations);
    } else {
      CVodeGetNumSteps(memory, &s.steps);
      CVodeGetNumRhsEvals(memory, &s.rhs_evaluations);
    }
    return s;
  }
};

SolverWorkspace::SolverWorkspace() : impl_(std::make_unique<Impl>()) {}
SolverWorkspace::~SolverWorkspace() = default;
SolverWorkspace::SolverWorkspace(SolverWorkspace&&) noexcept = default;
SolverWorkspace& SolverWorkspace::operator=(SolverWorkspace&&) noexcept = default;

SimulationResult SolverWorkspace::run(const ClosedLoopModel& model, const SimulationOptions& options) {
  if (!(options.horizon > 0.0) || !std::isfinite(options.horizon)) {
    throw InputError(fmt::format("horizon = {}: must be positive", options.horizon));
  }
  if (!(options.window_fraction > 0.0 && options.window_fraction <= 1.0)) {
    throw InputError(fmt::format("window_fraction = {}: must be in (0, 1]", options.window_fraction));
  }
  if (!(options.rtol > 0.0) || !(options.atol > 0.0)) {
    throw InputError(fmt::format("rtol = {}, atol = {}: tolerances must be positive", options.rtol,
                                 options.atol));
  }
  if (options.max_steps <= 0) throw InputError(fmt::format("max_steps = {}: must be positive", options.max_steps));

  SimulationResult result;
  const Experiment& experiment = model.experiment();
  const DisturbanceSignal& disturbance = experiment.disturbance;
  if (!experiment.loop.nominal_stable()) {
    result.status = RunStatus::kUnstableNominal;
    std::string poles;
    for (const auto& p : experiment.loop.nominal_poles()) {
      if (p.real() >= 0.0) poles += fmt::format(" {:.4g}{:+.4g}j", p.real(), p.imag());
    }
    result.message = "nominal loop is unstable: poles" + poles;
    result.metrics = DisturbanceMetrics{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
    return result;
  }

  const double horizon = options.horizon;
  const double window_length = options.window_fraction * horizon;
  const double mean_w = disturbance.mean_frequency(horizon - window_length, horizon);
  const double period = 2.0 * std::numbers::pi / mean_w;
  const double periods = std::floor(window_length / period + 1e-9);
  if (!(mean_w > 0.0) || periods < 1.0) {
    throw InputError(fmt::format("horizon = {}: the metrics window ({} s) holds no whole disturbance "
                                 "period ({:.4g} s at the mean w_d)", horizon, window_length, period));
  }
  const double window_start = horizon - periods * period;
  const double dt = period / options.samples_per_period;
  const long grid_points = static_cast<long>(std::floor(horizon / dt + 1e-9));
  const long window_index = grid_points - static_cast<long>(periods) * options.samples_per_period;

  const auto start = std::chrono::steady_clock::now();
  Impl& solver = *impl_;
  solver.prepare(model, options);
  const int integrals = model.integrals_offset();
  const double divergence = options.divergence_factor * (std::abs(disturbance.amplitude) + std::abs(experiment.reference));

  // |e| and time at the grid points: the coarse record the convergence time needs.
  std::vector<float> envelope;
  std::vector<double> envelope_times;
  envelope.reserve(grid_points + 2);
  envelope_times.reserve(grid_points + 2);
  double peak = 0.0, window_ise = 0.0, window_effort = 0.0;
  LoopSignals last{};
  // Grid t_j = horizon - (grid_points - j) dt, j = 0..grid_points, plus t = 0 first.
  for (long j = -1; j <= grid_points; ++j) {
    const double t = j < 0 ? 0.0 : horizon - static_cast<double>(grid_points - j) * dt;
    if (j >= 0 && t <= 0.0) continue;
    if (t > 0.0) {
      double reached = 0.0;
      const int flag = solver.advance(t, &reached);
      if (flag < 0) {
        result.status = RunStatus::kSolverError;
        result.message = fmt::format("{} at t = {:.6g}: {}", to_string(solver.kind), reached,
                                     solver.last_error.empty() ? std::to_string(flag) : solver.last_error);
        break;
      }
    }
    const double* x = N_VGetArrayPointer(solver.state);
    last = model.signals(t, x);
    if (!std::isfinite(last.e) || !std::isfinite(last.u) || !std::isfinite(x[integrals])) {
      result.status = RunStatus::kNonfinite;
      result.message = fmt::format("non-finite signal at t = {:.6g}", t);
      break;
    }
    const double magnitude = std::abs(last.e);
    peak = std::max(peak, magnitude);
    envelope.push_back(static_cast<float>(magnitude));
    envelope_times.push_back(t);
    if (magnitude > divergence) {
      result.status = RunStatus::kDiverged;
      result.message = fmt::format("|e| = {:.3g} exceeds {:.3g} at t = {:.6g}", magnitude, divergence, t);
      break;
    }
    if (j == window_index) {
      window_ise = x[integrals + 0];
      window_effort = x[integrals + 2];
    }
    if (options.keep_trace) {
      result.trace.push_back(TraceSample{t, last.e, last.y, last.u, last.c, last.d, last.w_hat});
    }
    if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) {
      result.status = RunStatus::kInterrupted;
      result.message = fmt::format("interrupted at t = {:.6g}", t);
      break;
    }
  }
  result.stats = solver.statistics();
  result.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  DisturbanceMetrics& m = result.metrics;
  m.window_start = window_start;
  m.mean_frequency = mean_w;
  m.baseline_amplitude = std::abs(disturbance.amplitude) * std::abs(model.cancellation_response(mean_w));
  m.peak_error = peak;
  if (result.status != RunStatus::kOk) {
    m.residual_amplitude = m.attenuation_db = m.ise = m.iae = m.effort_rms = kNaN;
    m.convergence_time = m.w_hat_final = m.freq_error = kNaN;
    return result;
  }
  const double* x = N_VGetArrayPointer(solver.state);
  const double window = horizon - window_start;
  m.ise = x[integrals + 0];
  m.iae = x[integrals + 1];
  m.residual_amplitude = std::sqrt(2.0 * std::max(0.0, m.ise - window_ise) / window);
  m.effort_rms = std::sqrt(std::max(0.0, x[integrals + 2] - window_effort) / window);
  m.attenuation_db = 20.0 * std::log10(m.residual_amplitude / m.baseline_amplitude);
  const double threshold = std::max(2.0 * m.residual_amplitude, 0.05 * m.baseline_amplitude);
  long last_above = -1;
  for (long k = static_cast<long>(envelope.size()) - 1; k >= 0; --k) {
    if (envelope[k] > threshold) {
      last_above = k;
      break;
    }
  }
  if (last_above < 0) {
    m.convergence_time = 0.0;
  } else {
    // The one-period envelope at t covers [t - period, t]: it stays below the threshold
    // from one period after the last sample above it.
    const double converged = envelope_times[last_above] + period;
    m.convergence_time = converged <= horizon ? converged : kNaN;
  }
  if (is_adaptive(model.settings().method)) {
    m.w_hat_final = last.w_hat;
    m.freq_error = last.w_hat - disturbance.frequency(horizon);
  } else {
    m.w_hat_final = m.freq_error = kNaN;
  }
  return result;
}

}  // namespace ctrlsweep::disturbance
