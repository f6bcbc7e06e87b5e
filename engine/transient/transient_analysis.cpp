#include "engine/transient/transient_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "engine/models/state_space.hpp"

namespace ctrlsweep {

namespace {

// The caller's options with the transfer function's fastest finite zero filled in.
StepResponseOptions with_zeros(const TransferFunction& tf, StepResponseOptions options) {
  for (const auto& z : tf.zeros()) options.fastest_zero = std::max(options.fastest_zero, std::abs(z));
  return options;
}

// G(s) seen at s = 2^e s': the same response with time t = t' / 2^e. The exponent e
// rounds log2 of the poles' geometric mean magnitude (|a_0 / a_n|^(1/n)), so the poles of
// the normalised system are of order one; the coefficients are multiplied by powers of
// two (exactly), c_i 2^{e (i - n)}, and the poles divided by 2^e.
struct TimeNormalization {
  TransferFunction tf;
  std::vector<std::complex<double>> poles;
  StepResponseOptions options;
  int exponent = 0;
  void restore_times(StepMetrics& m) const {
    for (double* t : {&m.rise_time, &m.settling_time, &m.transient_time, &m.peak_time}) *t = std::ldexp(*t, -exponent);
  }
};

TimeNormalization normalize_time(const TransferFunction& tf, const std::vector<std::complex<double>>& poles,
                                 const StepResponseOptions& options) {
  const Polynomial& den = tf.denominator();
  const int n = den.degree();
  const int exponent =
      root_scale_exponent(std::span<const double>(den.coefficients().data(), static_cast<std::size_t>(n) + 1));
  if (exponent == 0) return {tf, poles, options, 0};
  const auto scaled = [&](const Polynomial& p) {
    std::vector<double> c = p.coefficients();
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = std::ldexp(c[i], exponent * (static_cast<int>(i) - n));
    return Polynomial(std::move(c));
  };
  std::vector<std::complex<double>> scaled_poles;
  for (const auto& p : poles) scaled_poles.emplace_back(std::ldexp(p.real(), -exponent), std::ldexp(p.imag(), -exponent));
  StepResponseOptions scaled_options = options;
  if (scaled_options.horizon > 0.0) scaled_options.horizon = std::ldexp(options.horizon, exponent);
  scaled_options.fastest_zero = std::ldexp(options.fastest_zero, -exponent);
  return {TransferFunction(scaled(tf.numerator()), scaled(den)), std::move(scaled_poles), scaled_options, exponent};
}

// The zero-order-hold response of the normalised system (times in its units).
StepResponse hold_response(const TimeNormalization& normalized) {
  return StepResponse::simulate(StateSpace::from_transfer_function(normalized.tf), normalized.poles,
                                normalized.options);
}

}  // namespace

std::string_view to_string(StepPath path) {
  switch (path) {
    case StepPath::kModal: return "modal";
    case StepPath::kClustered: return "clustered";
    case StepPath::kZeroOrderHold: return "zero_order_hold";
  }
  return "?";
}

StepResponse simulate_step(const TransferFunction& tf, const StepResponseOptions& options) {
  return StepResponse::simulate(StateSpace::from_transfer_function(tf), tf.poles(),
                                with_zeros(tf, options));
}

StepTrace step_trace(const TransferFunction& tf) {
  StepResponseOptions options;
  options.max_initial_samples = 4096;
  const TimeNormalization normalized = normalize_time(tf, tf.poles(), with_zeros(tf, options));
  const StepResponse response = hold_response(normalized);
  const LinearSignal y = response.output_signal(0);
  StepTrace trace;
  for (int k = 0; k < response.samples(); ++k) {
    trace.times.push_back(std::ldexp(response.time(k), -normalized.exponent));
    trace.values.push_back(response.value(y, k));
  }
  return trace;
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
  if (options.pole_metrics) analysis.pole = pole_metrics(analysis.poles);
  bool done = false;
  if (options.method != StepMethod::kZeroOrderHold) {
    std::optional<ModalStepResponse> modal =
        ModalStepResponse::simulate(tf, analysis.poles, options.step, workspace.modal);
    if (modal) {
      analysis.step = step_metrics(*modal, modal->final_value(), options.metrics);
      analysis.path = StepPath::kModal;
      analysis.samples = modal->samples();
      workspace.modal = std::move(*modal).release_storage();
      done = true;
    }
  }
  if (!done) {
    const TimeNormalization normalized = normalize_time(tf, analysis.poles, with_zeros(tf, options.step));
    if (options.method != StepMethod::kZeroOrderHold) {
      const std::optional<ClusteredStepResponse> clustered =
          ClusteredStepResponse::simulate(normalized.tf, normalized.poles, normalized.options);
      if (clustered) {
        analysis.step = step_metrics(*clustered, clustered->final_value(), options.metrics);
        analysis.path = StepPath::kClustered;
        analysis.samples = clustered->samples();
        done = true;
      }
    }
    if (!done) {
      const StepResponse response = hold_response(normalized);
      analysis.step = step_metrics(response, 0, options.metrics);
      analysis.path = StepPath::kZeroOrderHold;
      analysis.samples = response.samples();
    }
    normalized.restore_times(analysis.step);
  }
  if (options.frequency) analysis.frequency = frequency_metrics(tf, options.frequency_options);
  return analysis;
}

}  // namespace ctrlsweep
