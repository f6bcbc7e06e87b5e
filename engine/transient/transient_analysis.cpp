#include "engine/transient/transient_analysis.hpp"

#include <algorithm>

#include "engine/models/state_space.hpp"

namespace ctrlsweep {

namespace {

// The caller's options with the transfer function's fastest finite zero filled in.
StepResponseOptions with_zeros(const TransferFunction& tf, StepResponseOptions options) {
  for (const auto& z : tf.zeros()) options.fastest_zero = std::max(options.fastest_zero, std::abs(z));
  return options;
}

}  // namespace

StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options) {
  return StepResponse::simulate(StateSpace::from_transfer_function(tf), tf.poles(),
                                with_zeros(tf, options));
}

TransientAnalysis analyze_transient(const TransferFunction& tf,
                                    const TransientAnalysisOptions& options) {
  return analyze_transient(tf, tf.poles(), options);
}

TransientAnalysis analyze_transient(const TransferFunction& tf, std::vector<std::complex<double>> poles,
                                    const TransientAnalysisOptions& options) {
  TransientAnalysisWorkspace workspace;
  return analyze_transient(tf, std::move(poles), options, workspace);
}

TransientAnalysis analyze_transient(const TransferFunction& tf, std::vector<std::complex<double>> poles,
                                    const TransientAnalysisOptions& options, TransientAnalysisWorkspace& workspace) {
  TransientAnalysis analysis;
  analysis.poles = std::move(poles);
  analysis.pole = pole_metrics(analysis.poles);
  if (options.method != StepMethod::kZeroOrderHold) {
    std::optional<ModalStepResponse> modal =
        ModalStepResponse::simulate(tf, analysis.poles, options.step, workspace.modal);
    if (modal) {
      analysis.step = step_metrics(*modal, modal->final_value(), options.metrics);
      analysis.modal = true;
      analysis.samples = modal->samples();
      workspace.modal = std::move(*modal).release_storage();
    }
  }
  if (!analysis.modal) {
    const StepResponse response = StepResponse::simulate(StateSpace::from_transfer_function(tf),
                                                         analysis.poles, with_zeros(tf, options.step));
    analysis.step = step_metrics(response, 0, options.metrics);
    analysis.samples = response.samples();
  }
  if (options.frequency) analysis.frequency = frequency_metrics(tf, options.frequency_options);
  return analysis;
}

}  // namespace ctrlsweep
