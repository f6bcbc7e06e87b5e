#pragma once
// TransientAnalysis: everything the transient family reports about one closed-loop
// transfer function: poles, exact step-response metrics, frequency and pole metrics.
// This is the unit of work of a transient sweep point and of `ctrlsweep analyze step`.
//
// The step response is evaluated, in this order, by
//   1. partial fractions on a mode-adaptive grid (ModalStepResponse) when the poles are
//      distinct enough for single residues to be accurate and G(0) != 0;
//   2. partial fractions over clusters of poles (ClusteredStepResponse: confluent
//      divided differences) for repeated or clustered poles, large residues, G(0) = 0;
//   3. the exact zero-order-hold propagation (StepResponse) where neither decomposition
//      passes its checks.
// All three are exact between samples and bracket every event on a grid whose step is
// set by the fastest mode still alive (1, 2) or by the fastest pole (3). Paths 2 and 3
// run on the system with time normalised by a power of two near the poles' geometric
// mean magnitude (s = 2^e s'), so a system and its time-scaled copy give the same
// metrics to rounding; path 1 needs no normalisation (its arithmetic is relative to the
// poles). The tests hold each path against independent references and against each other.

#include <complex>
#include <string_view>
#include <vector>

#include "engine/models/transfer_function.hpp"
#include "engine/transient/clustered_step_response.hpp"
#include "engine/transient/frequency_metrics.hpp"
#include "engine/transient/modal_step_response.hpp"
#include "engine/transient/pole_metrics.hpp"
#include "engine/transient/step_metrics.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

enum class StepMethod {
  kAutomatic,      // partial fractions (single, then clustered) where they pass their checks, else zero-order hold
  kZeroOrderHold,  // always the zero-order-hold propagation (the reference path)
};

// Which evaluation produced a TransientAnalysis's step metrics.
enum class StepPath { kModal, kClustered, kZeroOrderHold };
std::string_view to_string(StepPath path);  // "modal" | "clustered" | "zero_order_hold"

struct TransientAnalysisOptions {
  StepResponseOptions step;
  StepMetricsOptions metrics;
  FrequencyMetricsOptions frequency_options;
  StepMethod method = StepMethod::kAutomatic;
  bool frequency = true;
  bool pole_metrics = true;  // false: `pole` left default (a caller that has them already)
};

struct TransientAnalysis {
  std::vector<std::complex<double>> poles;
  PoleMetrics pole;
  StepMetrics step;
  FrequencyMetrics frequency;
  StepPath path = StepPath::kModal;  // which evaluation produced `step`
  int samples = 0;                   // size of the sample grid the events were bracketed on
};

// Step response of a proper transfer function by exact ZOH (controllable canonical
// realisation, poles from the denominator's roots). Throws InputError when the function
// is improper or unstable.
StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options = {});

// The step response's samples for a stored trace: the exact zero-order-hold samples of
// the time-normalised system on a uniform grid of at most 4,096 steps over the initial
// horizon (a trace needs samples, not events), extended until settled, with times in the
// system's own units. Throws as simulate_step does.
struct StepTrace {
  std::vector<double> times, values;
};
StepTrace step_trace(const TransferFunction& tf);

// Memory one thread reuses from one analysis to the next (the modal step response's
// sample and mode arrays), so that a sweep allocates it only while it grows. Movable;
// never shared between threads; its contents carry nothing from one analysis to the next.
struct TransientAnalysisWorkspace {
  ModalStepResponse::Storage modal;
};

// Throws InputError for an improper or unstable tf (the poles are named in the message).
TransientAnalysis analyze_transient(const TransferFunction& tf,
                                    const TransientAnalysisOptions& options = {});
// The same with the poles (roots of tf's denominator) already computed by the caller.
TransientAnalysis analyze_transient(const TransferFunction& tf, std::vector<std::complex<double>> poles,
                                    const TransientAnalysisOptions& options = {});
// The same, with memory reused through `workspace` (the results are identical).
TransientAnalysis analyze_transient(const TransferFunction& tf, std::vector<std::complex<double>> poles,
                                    const TransientAnalysisOptions& options, TransientAnalysisWorkspace& workspace);

}  // namespace ctrlsweep
