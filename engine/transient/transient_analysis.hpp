#pragma once
// TransientAnalysis: everything the transient family reports about one closed-loop
// transfer function: poles, exact step-response metrics, frequency and pole metrics.
// This is the unit of work of a transient sweep point and of `ctrlsweep analyze step`.
//
// The step response is evaluated by partial fractions on a mode-adaptive grid
// (ModalStepResponse) when the poles are distinct enough for that to be accurate, and
// by the exact zero-order-hold propagation (StepResponse) otherwise: repeated or
// clustered poles, G(0) = 0. Both are exact; the tests hold each against independent
// references and against each other.

#include <complex>
#include <vector>

#include "engine/models/transfer_function.hpp"
#include "engine/transient/frequency_metrics.hpp"
#include "engine/transient/modal_step_response.hpp"
#include "engine/transient/pole_metrics.hpp"
#include "engine/transient/step_metrics.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

enum class StepMethod {
  kAutomatic,      // partial fractions where well conditioned, else zero-order hold
  kZeroOrderHold,  // always the zero-order-hold propagation (the reference path)
};

struct TransientAnalysisOptions {
  StepResponseOptions step;
  StepMetricsOptions metrics;
  FrequencyMetricsOptions frequency_options;
  StepMethod method = StepMethod::kAutomatic;
  bool frequency = true;
};

struct TransientAnalysis {
  std::vector<std::complex<double>> poles;
  PoleMetrics pole;
  StepMetrics step;
  FrequencyMetrics frequency;
  bool modal = false;  // which evaluation produced `step`
  int samples = 0;     // size of the sample grid the events were bracketed on
};

// Step response of a proper transfer function by exact ZOH (controllable canonical
// realisation, poles from the denominator's roots). Throws InputError when the function
// is improper or unstable.
StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options = {});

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
