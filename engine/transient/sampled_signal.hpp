#pragma once
// SampledSignal: a scalar signal known exactly at every time of [0, horizon], with its
// values and first derivatives stored on a (possibly non-uniform) increasing time grid.
//
// This is what the event locator (SignalTrack) and the step metrics need from a
// response, whichever way it was computed: the exact zero-order-hold state propagation
// (StepResponse, any proper LTI system) or the partial-fraction sum of a transfer
// function with distinct poles (ModalStepResponse). The samples bracket events; at()
// solves them exactly between samples.
//
// Contract for implementations: times() is strictly increasing and starts at 0;
// values()[k] and slopes()[k] are the signal and its derivative at times()[k]; at(t) is
// exact (to rounding) for any t in [0, times().back()]. Implementations are value types.

#include <span>

namespace ctrlsweep {

struct SignalJet {
  double value = 0.0;
  double slope = 0.0;      // first time derivative
  double curvature = 0.0;  // second time derivative
};

class SampledSignal {
 public:
  virtual ~SampledSignal() = default;

  virtual std::span<const double> times() const = 0;
  virtual std::span<const double> values() const = 0;
  virtual std::span<const double> slopes() const = 0;
  // Exact value and derivatives at any t in [0, horizon()].
  virtual SignalJet at(double t) const = 0;
  // True when slopes()[k] lies within its own rounding error, so that its sign means
  // nothing. Where a signal is a sum of terms that cancel (a step response's modes at the
  // flat start y ~ t^n of an all-pole G), the computed slope there is rounding noise, and
  // an event search that trusted its sign would chase it. Default: every sign is trusted.
  virtual bool slope_is_rounding(int /*k*/) const { return false; }

  int samples() const { return static_cast<int>(times().size()); }
  double horizon() const { return times().back(); }

 protected:
  SampledSignal() = default;
  SampledSignal(const SampledSignal&) = default;
  SampledSignal& operator=(const SampledSignal&) = default;
  SampledSignal(SampledSignal&&) = default;
  SampledSignal& operator=(SampledSignal&&) = default;
};

}  // namespace ctrlsweep
