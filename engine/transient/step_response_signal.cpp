#include "engine/transient/step_response_signal.hpp"

namespace ctrlsweep {

StepResponseSignal::StepResponseSignal(const StepResponse& response, LinearSignal signal)
    : response_(&response),
      signal_(std::move(signal)),
      slope_(response.derivative(signal_)),
      curvature_(response.derivative(slope_)) {
  const int n = response.samples();
  times_.resize(n);
  values_.resize(n);
  slopes_.resize(n);
  for (int k = 0; k < n; ++k) {
    times_[k] = response.time(k);
    values_[k] = response.value(signal_, k);
    slopes_[k] = response.value(slope_, k);
  }
}

SignalJet StepResponseSignal::at(double t) const {
  const Eigen::VectorXd x = response_->state_at(t);
  return SignalJet{signal_.row.dot(x) + signal_.offset, slope_.row.dot(x) + slope_.offset,
                   curvature_.row.dot(x) + curvature_.offset};
}

}  // namespace ctrlsweep
