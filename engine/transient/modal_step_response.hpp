#pragma once
// ModalStepResponse: the unit-step response of a stable, proper SISO transfer function
// G = N/D with distinct poles, by partial fractions:
//
//   y(t) = G(0) + sum_i r_i e^{p_i t},   r_i = N(p_i) / (p_i D'(p_i)),
//
// exact at any t (one complex exponential per mode; a conjugate pair is one mode), and
// sampled on a grid that adapts to the modes. The step is resolution / |p| of the fastest
// mode whose amplitude |r_i| e^{Re(p_i) t} is still above 1e-10 of |G(0)| (capped at
// horizon / modal_min_samples), and it doubles as fast modes die out: the sample count grows
// with the number of modes, not with the spread max|p| / min|Re p| that a uniform grid
// pays for. Once a single real mode is alive (y - G(0) is then one exponential, monotone up
// to the inactive modes' residue below the metrics' noise floor) only the cap limits it.
// Samples advance by the exact recurrence z_i <- z_i e^{p_i h}; where G has zeros, ten
// geometric samples h/1024 .. h/2 inside the first step catch a start that dips or turns
// back there (zero slope at t = 0 with relative degree >= 2, fast zeros).
//
// The horizon is the first time at which the sum of the mode amplitudes falls below
// 1e-9 |G(0)|: a bound on |y - G(0)| for all later times (not a tail check), at the level
// under which the step metrics count an excess as rounding noise, so no overshoot,
// undershoot or late extremum can lie beyond it.
//
// A response that returns to zero (G(0) = 0: the control effort of a loop around a plant
// with an integrator, a washout) has no |G(0)| to measure against: every tolerance here
// is then relative to sum |r_i|, a bound on max |y|, checked again against the sampled
// peak once the response is known, and the path is kept only where sum |r_i| is at most
// 1e3 times that peak (the thresholds then stay within 1e3 of their peak-relative values).
//
// Partial fractions lose accuracy when residues are large and cancel (repeated or
// clustered poles): simulate() returns std::nullopt when the sum of |r_i| exceeds 1e6
// |G(0)| (1e6 times the peak where G(0) = 0), when the error bound from the poles' own
// uncertainty (|r_i| dp_i / (e |Re p_i|), dp_i = max(|D(p_i)|, rounding of D) / |D'(p_i)|)
// exceeds 1e-8 |G(0)| (of the peak), when y(0) = G(0) + sum r_i does not reproduce the
// direct feedthrough to 1e-9, when the poles are not conjugate-symmetric, or when G = 0;
// the caller then uses the clustered partial fractions or the exact zero-order-hold
// StepResponse, which handles every case.
//
// Value type (copyable, movable); simulate() is a pure function.

#include <complex>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "engine/models/transfer_function.hpp"
#include "engine/transient/sampled_signal.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {

class ModalStepResponse final : public SampledSignal {
  struct Mode {
    std::complex<double> pole;
    std::complex<double> value;      // w r   (w = 2 for a conjugate pair, else 1)
    std::complex<double> slope;      // w r p
    std::complex<double> curvature;  // w r p^2
  };
  struct PoleTerm {
    std::complex<double> denominator;  // p D'(p)
    double uncertainty = 0.0;          // of the polished pole
  };

 public:
  // The sample and mode arrays, handed from one response to the next by a caller that
  // evaluates many transfer functions (one per thread: simulate() takes them over, and
  // release_storage() gives them back once the response has been read), so that they are
  // allocated only while they grow. What they hold between uses is meaningless. Copyable
  // and movable; default-constructed it is empty.
  class Storage {
   public:
    Storage() = default;
    Storage(const Storage&) = default;
    Storage& operator=(const Storage&) = default;
    // A moved-from Storage is empty (no arrays, no samples in use).
    Storage(Storage&& other) noexcept { *this = std::move(other); }
    Storage& operator=(Storage&& other) noexcept {
      times_ = std::move(other.times_), values_ = std::move(other.values_), slopes_ = std::move(other.slopes_);
      scratch_ = std::move(other.scratch_);
      modes_ = std::move(other.modes_);
      representatives_ = std::move(other.representatives_), all_poles_ = std::move(other.all_poles_);
      residuals_ = std::move(other.residuals_);
      pole_terms_ = std::move(other.pole_terms_);
      decomposed_den_ = std::move(other.decomposed_den_), decomposed_poles_ = std::move(other.decomposed_poles_);
      decomposed_ = std::exchange(other.decomposed_, false);
      size_ = std::exchange(other.size_, 0);
      return *this;
    }

   private:
    friend class ModalStepResponse;
    // Whether the decomposition held is that of `den` (lowest power first) and `poles`.
    bool decomposition_matches(const std::vector<double>& den, std::span<const std::complex<double>> poles) const;
    // Polishes the poles and computes each representative's p D'(p) and uncertainty;
    // false (nothing held) where the modal path does not apply to D.
    bool decompose(const std::vector<double>& den, int degree, std::span<const std::complex<double>> poles);

    std::vector<double> times_, values_, slopes_;  // capacity; samples in use: size_
    std::vector<double> scratch_;                  // the sampler's per-mode arrays
    std::vector<Mode> modes_;
    // simulate()'s per-pole arrays: one pole per mode (polished), all poles, |D| at each.
    std::vector<std::complex<double>> representatives_, all_poles_;
    std::vector<double> residuals_;
    // Per representative: p D'(p), and the pole's uncertainty max(|D(p)|, rounding of D)
    // / |D'(p)|; for the denominator and poles below, while decomposed_.
    std::vector<PoleTerm> pole_terms_;
    std::vector<double> decomposed_den_;
    std::vector<std::complex<double>> decomposed_poles_;
    bool decomposed_ = false;
    std::size_t size_ = 0;
  };

  // `poles`: the roots of tf's denominator (polished here by Newton steps). Uses
  // options.horizon (> 0: exactly this long), resolution, modal_min_samples and max_samples
  // (settled_fraction is the zero-order-hold path's; horizon_factor serves only when every
  // mode is negligible from the start). Throws InputError for an improper tf or an unstable pole,
  // std::runtime_error beyond max_samples. The arrays of `storage` are taken over and
  // overwritten; where the result is std::nullopt they are left in `storage` for the
  // next call (where simulate() throws, they are dropped).
  static std::optional<ModalStepResponse> simulate(const TransferFunction& tf,
                                                   std::span<const std::complex<double>> poles,
                                                   const StepResponseOptions& options, Storage& storage);
  static std::optional<ModalStepResponse> simulate(const TransferFunction& tf,
                                                   std::span<const std::complex<double>> poles,
                                                   const StepResponseOptions& options = {});

  double final_value() const { return final_value_; }
  int modes() const { return static_cast<int>(storage_.modes_.size()); }
  // The arrays back for the next simulate(); the response is empty afterwards.
  Storage release_storage() &&;

  std::span<const double> times() const override { return {storage_.times_.data(), storage_.size_}; }
  std::span<const double> values() const override { return {storage_.values_.data(), storage_.size_}; }
  std::span<const double> slopes() const override { return {storage_.slopes_.data(), storage_.size_}; }
  SignalJet at(double t) const override;
  // |slopes()[k]| within 16 ulps of the sum of the modes' slope terms |w r_i p_i|
  // e^{Re(p_i) t} at times()[k] (a compare against that sum at t = 0 first: no
  // exponentials for the slopes that are clearly not).
  bool slope_is_rounding(int k) const override;

 private:
  ModalStepResponse() = default;
  void sample(const StepResponseOptions& options, double horizon, bool start_ladder);

  double final_value_ = 0.0;
  // What the tolerances are relative to: |G(0)|, or sum |w r_i| where G(0) = 0.
  double scale_ = 0.0;
  double slope_terms_ = 0.0;  // sum of |w r_i p_i|: the slope terms' size at t = 0
  Storage storage_;
};

}  // namespace ctrlsweep
