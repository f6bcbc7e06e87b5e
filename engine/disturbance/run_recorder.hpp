#pragma once
// Internal to the disturbance simulation: the sampling plan and the metric recorder
// shared by the SUNDIALS path (simulation.cpp) and the exact matrix-exponential path for
// linear time-invariant loops (exact_linear_run.cpp), so both report identical metrics
// definitions.

#include <chrono>
#include <string>
#include <vector>

#include "engine/disturbance/simulation.hpp"

namespace ctrlsweep::disturbance::detail {

// 3-point Gauss-Legendre on [0, 1]: int |e| over each grid interval on both paths.
inline constexpr double kGaussNodes[3] = {0.1127016653792583, 0.5, 0.8872983346207417};
inline constexpr double kGaussWeights[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

// Samples t_j = horizon - (grid_points - j) dt (only t > 0 are used) after t = 0, with
// dt = period / samples_per_period; the metrics window starts at grid index window_index.
struct RunPlan {
  double horizon = 0.0, period = 0.0, mean_frequency = 0.0, window_start = 0.0, dt = 0.0;
  long grid_points = 0, window_index = 0;
  double time(long j) const { return horizon - static_cast<double>(grid_points - j) * dt; }
  long first_positive() const;  // smallest j with time(j) > 0
};

// Validates the options (InputError) and lays out the grid.
RunPlan make_run_plan(const ClosedLoopModel& model, const SimulationOptions& options);

class MetricsRecorder {
 public:
  MetricsRecorder(const ClosedLoopModel& model, const SimulationOptions& options, const RunPlan& plan,
                  SimulationResult& result);
  // Records one sample; false when the run must stop (status and message set).
  bool record(double t, const LoopSignals& s, bool finite_integrals);
  // Integrals accumulated up to the window start (ise, effort); the window's own are the
  // totals at the horizon less these.
  void mark_window(double ise, double effort);
  // The window's integrals summed over the window itself (the exact paths): where a method
  // cancels far below the transient's energy, the difference of two running totals would
  // lose them to rounding.
  void set_window_integrals(double ise, double effort);
  // Fills the metrics from the totals at the horizon (or NaNs for a failed run).
  void finish(double ise, double iae, double effort, const LoopSignals& last);

 private:
  const ClosedLoopModel& model_;
  const SimulationOptions& options_;
  const RunPlan& plan_;
  SimulationResult& result_;
  double divergence_ = 0.0, peak_ = 0.0, window_ise_ = 0.0, window_effort_ = 0.0;
  bool window_summed_ = false;
  double window_sum_ise_ = 0.0, window_sum_effort_ = 0.0;
  std::vector<float> envelope_;
  std::vector<double> envelope_times_;
};

// The end of an exact run (no right-hand side evaluated): its statistics, `steps` the
// steps of its discretisation, and the recorder's metrics.
void finish_exact_run(MetricsRecorder& recorder, SimulationResult& result, std::chrono::steady_clock::time_point start,
                      long steps, double ise, double iae, double effort, const LoopSignals& last);

// The loop's signals at state x of its linear form, q = cos(periodic_frequency t +
// periodic_phase) (0 for a time-invariant loop).
LoopSignals signals_of(const LinearForm& form, const Eigen::VectorXd& x, double q);
// The same loop with its states balanced (exactly, by powers of two).
LinearForm balanced(LinearForm form);

// The exact run of a linear time-invariant loop (model.is_linear_time_invariant()).
SimulationResult run_exact(const ClosedLoopModel& model, const SimulationOptions& options);
// The run of a linear time-periodic loop (model.is_linear_time_periodic()) by its
// one-period map (exact_periodic_run.cpp), where periodic_map_refusal() is empty.
SimulationResult run_exact_periodic(const ClosedLoopModel& model, const SimulationOptions& options);
// Why the one-period map does not suit this run (too many pieces or too much memory for a
// slow dither against a fast loop, or too few periods in the horizon to pay for it); empty
// where it does.
std::string periodic_map_refusal(const ClosedLoopModel& model, const SimulationOptions& options);

}  // namespace ctrlsweep::disturbance::detail
