#pragma once
// TransientAnalysis: everything the transient family reports about one closed-loop
// transfer function: poles, exact step-response metrics, frequency and pole metrics.
// This is the unit of work of a transient sweep point and of `ctrlsweep analyze step`.

#include <complex>
#include <vector>

#include "frequency_metrics.hpp"
#include "pole_metrics.hpp"
#include "step_metrics.hpp"
#include "step_response.hpp"
#include "transfer_function.hpp"

namespace ctrlsweep {

struct TransientAnalysisOptions {
  StepResponseOptions step;
  StepMetricsOptions metrics;
  bool frequency = true;  // frequency metrics cost about as much as the step metrics
};

struct TransientAnalysis {
  std::vector<std::complex<double>> poles;
  PoleMetrics pole;
  StepMetrics step;
  FrequencyMetrics frequency;
};

// Step response of a proper transfer function by exact ZOH (controllable canonical
// realisation, poles from the denominator's roots). Throws InputError when the function
// is improper or unstable.
StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options = {});

// Throws InputError for an improper or unstable tf (the poles are named in the message).
TransientAnalysis analyze_transient(const TransferFunction& tf,
                                    const TransientAnalysisOptions& options = {});
// The same with the poles (roots of tf's denominator) already computed by the caller.
TransientAnalysis analyze_transient(const TransferFunction& tf, std::vector<std::complex<double>> poles,
                                    const TransientAnalysisOptions& options = {});

}  // namespace ctrlsweep
