#pragma once
// StepResponseSignal: one linear signal (an output, or a derivative of one) of an exact
// zero-order-hold StepResponse, seen as a SampledSignal on the response's uniform grid.
// Evaluation between samples uses StepResponse::state_at (exact). It borrows the
// response, which must outlive it; copyable and movable.

#include <vector>

#include "engine/transient/sampled_signal.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

class StepResponseSignal final : public SampledSignal {
 public:
  StepResponseSignal(const StepResponse& response, LinearSignal signal);

  std::span<const double> times() const override { return times_; }
  std::span<const double> values() const override { return values_; }
  std::span<const double> slopes() const override { return slopes_; }
  SignalJet at(double t) const override;

 private:
  const StepResponse* response_;
  LinearSignal signal_, slope_, curvature_;
  std::vector<double> times_, values_, slopes_;
};

}  // namespace ctrlsweep
