#include "engine/disturbance/simulation.hpp"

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

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "engine/disturbance/dormand_prince.hpp"
#include "engine/disturbance/run_recorder.hpp"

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
  if (name == "auto") return Integrator::kAuto;
  if (name == "exact") return Integrator::kExact;
  if (name == "adams") return Integrator::kAdams;
  if (name == "bdf") return Integrator::kBdf;
  if (name == "erk") return Integrator::kErk;
  if (name == "dopri5") return Integrator::kDopri5;
  throw InputError(unknown_name("integrator", name, {"auto", "exact", "adams", "bdf", "erk", "dopri5"}));
}

std::string_view to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::kAuto: return "auto";
    case Integrator::kExact: return "exact";
    case Integrator::kAdams: return "adams";
    case Integrator::kBdf: return "bdf";
    case Integrator::kErk: return "erk";
    case Integrator::kDopri5: return "dopri5";
  }
  return "auto";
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
  DormandPrince54 dopri;
  std::vector<double> dopri_state;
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
      // Fused operations: the RK stage combinations become one loop instead of a chain of
      // N_VLinearSum calls (about half of an ERK run's time otherwise). Clones inherit it.
      N_VEnableFusedOps_Serial(state, SUNTRUE);
      std::copy(initial.begin(), initial.end(), N_VGetArrayPointer(state));
      if (kind == Integrator::kErk) {
        memory = ERKStepCreate(model_rhs, 0.0, state, context);
        if (memory == nullptr) throw std::runtime_error("ERKStepCreate failed");
        check(ERKStepSetErrHandlerFn(memory, record_error, &last_error), "ERKStepSetErrHandlerFn");
        check(ERKStepSetTableNum(memory, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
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
    // The integrals ride along without driving the step: infinite absolute tolerance.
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

namespace detail {

long RunPlan::first_positive() const {
  long j = 0;
  while (j <= grid_points && !(time(j) > 0.0)) ++j;
  return j;
}

RunPlan make_run_plan(const ClosedLoopModel& model, const SimulationOptions& options) {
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
  if (options.samples_per_period < 4) {
    throw InputError(fmt::format("samples_per_period = {}: must be >= 4", options.samples_per_period));
  }
  RunPlan plan;
  plan.horizon = options.horizon;
  const double window_length = options.window_fraction * options.horizon;
  const DisturbanceSignal& disturbance = model.experiment().disturbance;
  plan.mean_frequency = disturbance.mean_frequency(plan.horizon - window_length, plan.horizon);
  plan.period = 2.0 * std::numbers::pi / plan.mean_frequency;
  const double periods = std::floor(window_length / plan.period + 1e-9);
  if (!(plan.mean_frequency > 0.0) || periods < 1.0) {
    throw InputError(fmt::format("horizon = {}: the metrics window ({} s) holds no whole disturbance "
                                 "period ({:.4g} s at the mean w_d)", plan.horizon, window_length, plan.period));
  }
  plan.window_start = plan.horizon - periods * plan.period;
  plan.dt = plan.period / options.samples_per_period;
  // The recorder keeps one envelope sample per grid point: refuse, with the reason, a
  // run whose grid would not fit (and never cast an out-of-range double).
  const double grid_points = std::floor(plan.horizon / plan.dt + 1e-9);
  if (!(grid_points <= kMaxGridPointsPerRun)) {
    throw InputError(fmt::format("horizon = {:g} s at a mean w_d of {:.4g} rad/s: the run would record {:.3g} samples "
                                 "({} per disturbance period); at most {:.0e} are allowed: shorten the horizon",
                                 plan.horizon, plan.mean_frequency, grid_points, options.samples_per_period,
                                 kMaxGridPointsPerRun));
  }
  plan.grid_points = static_cast<long>(grid_points);
  plan.window_index = plan.grid_points - static_cast<long>(periods) * options.samples_per_period;
  return plan;
}

MetricsRecorder::MetricsRecorder(const ClosedLoopModel& model, const SimulationOptions& options,
                                 const RunPlan& plan, SimulationResult& result)
    : model_(model), options_(options), plan_(plan), result_(result) {
  const Experiment& experiment = model.experiment();
  divergence_ = options.divergence_factor *
                (std::abs(experiment.disturbance.amplitude) + std::abs(experiment.reference));
  envelope_.reserve(plan.grid_points + 2);
  envelope_times_.reserve(plan.grid_points + 2);
}

bool MetricsRecorder::record(double t, const LoopSignals& s, bool finite_integrals) {
  if (!std::isfinite(s.e) || !std::isfinite(s.u) || !finite_integrals) {
    result_.status = RunStatus::kNonfinite;
    result_.message = fmt::format("non-finite signal at t = {:.6g}", t);
    return false;
  }
  const double magnitude = std::abs(s.e);
  peak_ = std::max(peak_, magnitude);
  // |e| and time at the grid points: the coarse record the convergence time needs.
  envelope_.push_back(static_cast<float>(magnitude));
  envelope_times_.push_back(t);
  if (magnitude > divergence_) {
    result_.status = RunStatus::kDiverged;
    result_.message = fmt::format("|e| = {:.3g} exceeds {:.3g} at t = {:.6g}", magnitude, divergence_, t);
    return false;
  }
  if (options_.keep_trace) result_.trace.push_back(TraceSample{t, s.e, s.y, s.u, s.c, s.d, s.w_hat});
  if (options_.cancel != nullptr && options_.cancel->load(std::memory_order_relaxed)) {
    result_.status = RunStatus::kInterrupted;
    result_.message = fmt::format("interrupted at t = {:.6g}", t);
    return false;
  }
  return true;
}

void MetricsRecorder::mark_window(double ise, double effort) {
  window_ise_ = ise;
  window_effort_ = effort;
}

void MetricsRecorder::set_window_integrals(double ise, double effort) {
  window_summed_ = true;
  window_sum_ise_ = ise;
  window_sum_effort_ = effort;
}

void MetricsRecorder::finish(double ise, double iae, double effort, const LoopSignals& last) {
  DisturbanceMetrics& m = result_.metrics;
  const DisturbanceSignal& disturbance = model_.experiment().disturbance;
  m.window_start = plan_.window_start;
  m.mean_frequency = plan_.mean_frequency;
  m.baseline_amplitude =
      std::abs(disturbance.amplitude) * std::abs(model_.cancellation_response(plan_.mean_frequency));
  m.peak_error = peak_;
  if (result_.status != RunStatus::kOk) {
    m.residual_amplitude = m.attenuation_db = m.ise = m.iae = m.effort_rms = kNaN;
    m.convergence_time = m.w_hat_final = m.freq_error = kNaN;
    return;
  }
  const double window = plan_.horizon - plan_.window_start;
  m.ise = ise;
  m.iae = iae;
  const double window_ise = window_summed_ ? window_sum_ise_ : ise - window_ise_;
  const double window_effort = window_summed_ ? window_sum_effort_ : effort - window_effort_;
  m.residual_amplitude = std::sqrt(2.0 * std::max(0.0, window_ise) / window);
  m.effort_rms = std::sqrt(std::max(0.0, window_effort) / window);
  m.attenuation_db = 20.0 * std::log10(m.residual_amplitude / m.baseline_amplitude);
  const double threshold = std::max(2.0 * m.residual_amplitude, 0.05 * m.baseline_amplitude);
  long last_above = -1;
  for (long k = static_cast<long>(envelope_.size()) - 1; k >= 0; --k) {
    if (envelope_[k] > threshold) {
      last_above = k;
      break;
    }
  }
  if (last_above < 0) {
    m.convergence_time = 0.0;
  } else {
    // The one-period envelope at t covers [t - period, t]: it stays below the threshold
    // from one period after the last sample above it.
    const double converged = envelope_times_[last_above] + plan_.period;
    m.convergence_time = converged <= plan_.horizon ? converged : kNaN;
  }
  if (is_adaptive(model_.settings().method)) {
    m.w_hat_final = last.w_hat;
    m.freq_error = last.w_hat - disturbance.frequency(plan_.horizon);
  } else {
    m.w_hat_final = m.freq_error = kNaN;
  }
}

}  // namespace detail

SimulationResult SolverWorkspace::run(const ClosedLoopModel& model, const SimulationOptions& options) {
  const detail::RunPlan plan = detail::make_run_plan(model, options);
  SimulationResult result;
  const Experiment& experiment = model.experiment();
  if (!experiment.loop.nominal_stable()) {
    result.status = RunStatus::kUnstableNominal;
    std::string poles;
    for (const auto& p : experiment.loop.nominal_poles()) {
      if (p.real() >= 0.0) poles += fmt::format(" {:.4g}{:+.4g}j", p.real(), p.imag());
    }
    result.message = "nominal loop is unstable: poles" + poles;
    detail::MetricsRecorder(model, options, plan, result).finish(kNaN, kNaN, kNaN, LoopSignals{});
    return result;
  }
  const bool invariant = model.is_linear_time_invariant();
  const bool auto_or_exact = options.integrator == Integrator::kAuto || options.integrator == Integrator::kExact;
  // The one-period map where it pays; auto integrates the others.
  const std::string periodic_refusal = auto_or_exact && model.is_linear_time_periodic()
                                           ? detail::periodic_map_refusal(model, options)
                                           : std::string("not periodic");
  const bool periodic = model.is_linear_time_periodic() && periodic_refusal.empty();
  const bool exact = options.integrator == Integrator::kExact ||
                     (options.integrator == Integrator::kAuto && (invariant || periodic));
  if (exact) {
    if (model.is_linear_time_periodic() && !periodic) {
      throw InputError(fmt::format("integrator = exact: {}; use integrator = auto (dopri5 here) or another integrator",
                                   periodic_refusal));
    }
    if (!invariant && !periodic) {
      throw InputError(fmt::format("integrator = exact needs a linear loop (method none, didf, didf_averaged, "
                                   "afc_known or afc_fixed, at the constant profile); method {} with profile {} "
                                   "is not",
                                   to_string(model.settings().method), to_string(experiment.disturbance.profile)));
    }
    return periodic ? detail::run_exact_periodic(model, options) : detail::run_exact(model, options);
  }
  SimulationOptions solver_options = options;
  // The loops that reach here are non-stiff with fast periodic forcing (the dither, the
  // adaptive regressors): explicit Runge-Kutta with dense output suits them.
  if (solver_options.integrator == Integrator::kAuto) solver_options.integrator = Integrator::kDopri5;

  const auto start = std::chrono::steady_clock::now();
  Impl& solver = *impl_;
  const bool own = solver_options.integrator == Integrator::kDopri5;
  const int integrals = model.integrals_offset();
  double* state = nullptr;
  if (own) {
    DormandPrinceOptions dp;
    dp.rtol = options.rtol;
    dp.atol.assign(model.size(), std::numeric_limits<double>::infinity());
    std::fill(dp.atol.begin(), dp.atol.begin() + integrals, options.atol);
    dp.end_time = options.horizon;
    dp.max_steps = options.max_steps;
    const OdeFunction f{[](const void* context, double t, const double* x, double* dx) {
                          static_cast<const ClosedLoopModel*>(context)->rhs(t, x, dx);
                        },
                        &model};
    solver.dopri.reset(f, 0.0, model.initial_state(), dp);
    solver.dopri_state.assign(model.size(), 0.0);
    state = solver.dopri_state.data();
    std::copy_n(model.initial_state().begin(), model.size(), state);
  } else {
    solver.prepare(model, solver_options);
    state = N_VGetArrayPointer(solver.state);
  }
  const auto steps_taken = [&] { return own ? solver.dopri.steps() : solver.statistics().steps; };
  detail::MetricsRecorder recorder(model, options, plan, result);
  LoopSignals last{};
  double iae = 0.0, previous_t = 0.0;
  bool failed = false;
  const auto advance = [&](double t) {
    if (own) {
      const DormandPrince54::Status status = solver.dopri.evaluate(t, state);
      if (status != DormandPrince54::Status::kOk) {
        result.status = RunStatus::kSolverError;
        result.message = fmt::format(
            "dopri5 at t = {:.6g}: {}", solver.dopri.time(),
            status == DormandPrince54::Status::kStepLimit
                ? fmt::format("step limit max_steps = {} reached", options.max_steps)
                : status == DormandPrince54::Status::kNonfinite ? std::string("non-finite state")
                                                                 : std::string("step size too small"));
        failed = true;
      }
      return !failed;
    }
    double reached = 0.0;
    const int flag = solver.advance(t, &reached);
    if (flag < 0) {
      result.status = RunStatus::kSolverError;
      result.message = fmt::format("{} at t = {:.6g}: {}", to_string(solver.kind), reached,
                                   solver.last_error.empty() ? std::to_string(flag) : solver.last_error);
      failed = true;
    }
    return !failed;
  };
  for (long j = plan.first_positive() - 1; j <= plan.grid_points; ++j) {
    const bool initial = j < plan.first_positive();
    const double t = initial ? 0.0 : plan.time(j);
    if (!initial) {
      // int |e| over [previous_t, t]: Gauss-Legendre on the interpolated solution.
      const double h = t - previous_t;
      double abs_e = 0.0;
      for (int i = 0; i < 3 && !failed; ++i) {
        const double node = previous_t + detail::kGaussNodes[i] * h;
        if (advance(node)) abs_e += detail::kGaussWeights[i] * std::abs(model.signals(node, state).e);
      }
      if (failed || !advance(t)) break;
      iae += abs_e * h;
      // max_steps bounds the whole run (SUNDIALS' own limit is per output interval).
      const long steps = steps_taken();
      if (steps > options.max_steps) {
        result.status = RunStatus::kSolverError;
        result.message = fmt::format("{} at t = {:.6g}: step limit max_steps = {} reached",
                                     to_string(solver_options.integrator), t, options.max_steps);
        break;
      }
    }
    previous_t = t;
    const double* x = state;
    last = model.signals(t, x);
    if (!recorder.record(t, last, std::isfinite(x[integrals]))) break;
    if (j == plan.window_index) recorder.mark_window(x[integrals + 0], x[integrals + 1]);
  }
  if (own) {
    result.stats.steps = solver.dopri.steps();
    result.stats.rhs_evaluations = solver.dopri.rhs_evaluations();
  } else {
    result.stats = solver.statistics();
  }
  result.stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double* x = state;
  recorder.finish(x[integrals + 0], iae, x[integrals + 1], last);
  return result;
}

}  // namespace ctrlsweep::disturbance
