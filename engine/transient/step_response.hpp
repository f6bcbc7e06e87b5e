#pragma once
// Exact zero-order-hold step response of a stable single-input LTI system.
//
// With the augmented matrix M(h) = expm([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, 1]], the
// samples x_{k+1} = Phi x_k + Gamma are the exact continuous solution for u = 1, x(0) = 0
// at t_k = k h (no ODE solver, no discretisation error). Between samples the response is
// evaluated exactly too: M(h / 2^j) for j = 1..kLadderDepth come from the same scaling-
// and-squaring ladder that produced M(h), so state_at(t) composes them by the binary
// digits of (t - t_k) / h, and the rest, below h / 2^kLadderDepth, by its own matrix
// exponential. Metric events (crossings, extrema) are located from the samples and then
// solved on this exact evaluation.
//
// Horizon: from the slowest pole (horizon_factor / min |Re p|), then extended by half its
// length until the primary output has stayed inside a tight band around its final value
// over the last eighth of the horizon. Step: h <= resolution / max(|p|, |z|) and at least
// min_samples per initial horizon, so that every extremum and crossing is bracketed; a
// system whose poles span more than the grid can hold (max_hold_samples) is refused with a
// std::runtime_error rather than sampled too coarsely. (max_initial_samples > 0 caps the
// initial grid for callers that want samples only, such as a stored trace: events
// between its samples may then be missed.)
//
// StepResponse is a value type (copyable, movable); simulate() is a pure function.

#include <array>
#include <complex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "engine/models/state_space.hpp"

namespace ctrlsweep {

struct StepResponseOptions {
  double horizon = 0.0;          // > 0: simulate exactly this long, no extension
  double horizon_factor = 12.0;  // initial horizon = factor / min |Re p| (e^-12 ~ 6e-6)
  double resolution = 0.5;       // h <= resolution / max |p| (12.6 samples per fastest period)
  int min_samples = 128;         // at least this many samples over the initial horizon
  // The floor of the partial-fraction path (ModalStepResponse) over its horizon. Its step
  // is set by the modes still alive, which is what makes every event visible; the floor
  // bounds the step once a single real mode or none is alive (with floors of 2 and 128,
  // no metric of 46,000 systems moved by more than 2e-10).
  int modal_min_samples = 16;
  // Partial-fraction path (ModalStepResponse) only: end the grid as soon as |G(0)| plus a
  // bound on the modes' amplitudes, sum |w r_i| |e^{p_i t}|, falls below the largest |y|
  // sampled, since no later value can exceed it. Up to there the grid is the one the full
  // horizon would have, so the peak, max |y|, and its time are unchanged; every other
  // metric may read a cut response (an overshoot smaller than a deep undershoot can come
  // later). For a signal whose size is all that is read (a control effort).
  bool stop_once_peak_is_bounded = false;
  // A real mode limits the partial-fraction path's step to resolution / |p| while its
  // amplitude is above this share of |G(0)|, and below it to twice as much for each
  // further fall by 16 (the cubic Hermite screen's error, ~ amplitude (h |p|)^4 / 384, stays
  // at its value at this level). Complex pairs keep the resolution step until inactive.
  // 0: no grading (every live mode keeps its resolution step).
  double modal_graded_amplitude = 1e-4;
  int max_initial_samples = 0;   // > 0: cap the initial grid (samples only, see above)
  // Give up (std::runtime_error) beyond this many samples: on the partial-fraction paths
  // (three doubles a sample; 2e6 holds a pair with damping ratio ~2e-5 at unit |p|), and
  // on the zero-order hold (a state vector a sample).
  int max_samples = 2000000;
  int max_hold_samples = 400000;
  // Tail band relative to the response scale: 2e-5 keeps any late excursion (a slow mode
  // creeping past yfinal) well inside the 0.01-point overshoot tolerance the tests hold.
  double settled_fraction = 2e-5;
  int primary_output = 0;        // output whose settling drives the horizon extension
  // Magnitude of the fastest finite transmission zero (0 if none or unknown). Fast zeros
  // shape the response as fast poles do (a right-half-plane zero's early dip), so the
  // step also satisfies h <= resolution / fastest_zero.
  double fastest_zero = 0.0;
};

// A signal that is affine in the state under unit step input: value = row . x + offset.
struct LinearSignal {
  Eigen::RowVectorXd row;
  double offset = 0.0;
};

// Throws InputError naming the first pole with a non-negative (or non-finite) real part.
void require_stable_poles(std::span<const std::complex<double>> poles);
// The checks the partial-fraction paths share: InputError for an improper tf or an
// unstable pole; false where `poles` are not the n roots of a denominator of degree
// n >= 1 (nothing to decompose).
bool partial_fractions_apply(const TransferFunction& tf, std::span<const std::complex<double>> poles);

class StepResponse {
 public:
  static constexpr int kLadderDepth = 8;

  // Throws InputError if the system is not single-input, has no states, or has a pole
  // with non-negative real part (named in the message). `poles` may be passed when the
  // caller already has them (e.g. roots of a transfer function's denominator).
  static StepResponse simulate(const StateSpace& system, const StepResponseOptions& options = {});
  static StepResponse simulate(const StateSpace& system,
                               const std::vector<std::complex<double>>& poles,
                               const StepResponseOptions& options = {});

  double step() const { return step_; }
  int samples() const { return static_cast<int>(states_.cols()); }  // N + 1 (t_0 .. t_N)
  double time(int k) const { return k * step_; }
  double horizon() const { return time(samples() - 1); }
  int outputs() const { return static_cast<int>(c_.rows()); }
  const std::vector<std::complex<double>>& poles() const { return poles_; }
  // Steady-state value of each output, -C A^{-1} B + D.
  double final_value(int output) const { return final_values_(output); }

  // Output `output` (and its time derivatives) as a linear signal of the state.
  LinearSignal output_signal(int output) const;
  LinearSignal derivative(const LinearSignal& signal) const;

  double value(const LinearSignal& signal, int k) const;
  // Sampled state at t_k, in the internal (balanced) coordinates the signals use.
  auto state(int k) const { return states_.col(k); }
  // Exact state at any t in [0, horizon()].
  Eigen::VectorXd state_at(double t) const;
  double value_at(const LinearSignal& signal, double t) const;
  // Samples of a signal at t_0..t_N.
  Eigen::VectorXd sampled(const LinearSignal& signal) const;

 private:
  StepResponse() = default;
  void advance_to(int total_samples);
  void apply_ladder(int level, Eigen::VectorXd& x, Eigen::VectorXd& scratch) const;

  double step_ = 0.0;
  Eigen::MatrixXd a_, b_, c_, d_;  // balanced realisation
  Eigen::MatrixXd phi_;            // M(h) blocks
  Eigen::VectorXd gamma_;
  std::array<Eigen::MatrixXd, kLadderDepth + 1> ladder_phi_;
  std::array<Eigen::VectorXd, kLadderDepth + 1> ladder_gamma_;
  Eigen::MatrixXd states_;  // n x (N + 1)
  Eigen::VectorXd final_values_;
  std::vector<std::complex<double>> poles_;
};

}  // namespace ctrlsweep
