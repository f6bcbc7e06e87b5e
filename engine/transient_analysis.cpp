#include "transient_analysis.hpp"

#include "state_space.hpp"

namespace ctrlsweep {

StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options) {
  return StepResponse::simulate(StateSpace::from_transfer_function(tf), tf.poles(), options);
}

TransientAnalysis analyze_transient(const TransferFunction& tf,
                                    const TransientAnalysisOptions& options) {
  TransientAnalysis analysis;
  const StateSpace system = StateSpace::from_transfer_function(tf);
  analysis.poles = tf.poles();
  analysis.pole = pole_metrics(analysis.poles);
  const StepResponse response = StepResponse::simulate(system, analysis.poles, options.step);
  analysis.step = step_metrics(response, 0, options.metrics);
  if (options.frequency) analysis.frequency = frequency_metrics(tf, analysis.poles);
  return analysis;
}

}  // namespace ctrlsweep
