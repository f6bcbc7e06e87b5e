#include "engine/transient/modal_step_response.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>
#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/common/same_bits.hpp"
#include "engine/numerics/complex_magnitude.hpp"

namespace ctrlsweep {
namespace {

using Complex = std::complex<double>;

// Mode amplitude below which a mode no longer limits the sampling step, relative to
// |G(0)|: far below every metric tolerance and the 1e-9 overshoot noise floor.
constexpr double kInactiveAmplitude = 1e-10;
// ln 16: a real mode's step limit doubles for each fall of its amplitude by 16 below
// StepResponseOptions::modal_graded_amplitude (sample()).
constexpr double kLn16 = 2.772588722239781;
// Largest sum |r_i| / |G(0)| accepted: rounding in the cancelling sum stays ~1e-10.
constexpr double kMaxCancellation = 1e6;
// Where G(0) = 0 the grid's and the horizon's thresholds are relative to sum |r_i| (the
// peak is not known before the samples): accepted only while sum |r_i| is at most this
// many times the sampled peak, so that those thresholds are within a factor 1e3 of the
// same ones relative to the peak (the horizon's tail below 1e-6 of the peak).
constexpr double kMaxZeroGainSpread = 1e3;
constexpr double kIdentityTolerance = 1e-9;
// A mode factor below this is set to exactly 0: its term is then below 1e-200 of |G(0)|
// (residues are bounded by 1e6 |G(0)|), far under rounding, and the recurrence never
// enters the subnormal range, whose arithmetic is ~100x slower (a mode at 752 rad/s
// passes 1e-308 within a second).
constexpr double kFlushToZero = 1e-200;
constexpr double kFlushExponent = -460.51701859880914;  // ln(kFlushToZero)
// The horizon ends where the sum of the mode amplitudes falls below this share of
// |G(0)|: the 1e-9 under which step metrics count an excess as rounding noise.
constexpr double kTailBound = 1e-9;
// Geometric samples inside the first step (see sample()).
constexpr int kStartLadder = 10;
// Largest accepted bound on |y - exact| from the poles' own uncertainty, relative to
// |G(0)| (see simulate()). The bound is pessimistic (rounding of D summed in absolute
// value, worst-case time factor): 1e-8 keeps the true error orders of magnitude below
// the 1e-4 relative that metric tolerances allow, and still resolves the 4e-7 overshoots
// of the ratio-scaled Butterworth-6 near k ~ 1.242 (its double pole is at k ~ 1.204).
constexpr double kMaxPoleError = 1e-8;

// Complex products written out (std::complex's operator* checks for NaN and infinities
// in a library call, several times the cost of the arithmetic).
struct Cx {
  double re, im;
};
inline Cx mul(Cx a, Cx b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }

// a / b (b finite and nonzero) by Smith's method: std::complex's quotient calls libgcc's
// __divdc3, which also rescues infinities and NaNs, at several times the cost.
inline Complex divide(Complex a, Complex b) {
  if (std::abs(b.real()) >= std::abs(b.imag())) {
    const double r = b.imag() / b.real(), d = b.real() + b.imag() * r;
    return {(a.real() + a.imag() * r) / d, (a.imag() - a.real() * r) / d};
  }
  const double r = b.real() / b.imag(), d = b.real() * r + b.imag();
  return {(a.real() * r + a.imag()) / d, (a.imag() * r - a.real()) / d};
}

// Value and derivative of p at s in one Horner pass.
std::pair<Complex, Complex> horner_with_derivative(const std::vector<double>& c, int degree, Complex s) {
  Cx value{c[degree], 0.0}, slope{0.0, 0.0};
  const Cx z{s.real(), s.imag()};
  for (int i = degree - 1; i >= 0; --i) {
    slope = mul(slope, z);
    slope.re += value.re;
    slope.im += value.im;
    value = mul(value, z);
    value.re += c[i];
  }
  return {{value.re, value.im}, {slope.re, slope.im}};
}

// One or two Newton steps on the denominator, kept only while they reduce |D(p)|: the
// modal sum uses the poles as the dynamics, so they should be as exact as D allows.
// Returns the polished pole and |D| there.
struct PolishedPole {
  Complex pole;
  double residual;
};
PolishedPole polish(const std::vector<double>& den, int degree, Complex p) {
  auto [value, slope] = horner_with_derivative(den, degree, p);
  for (int iteration = 0; iteration < 2 && value != 0.0 && slope != 0.0; ++iteration) {
    const Complex next = p - divide(value, slope);
    const auto [next_value, next_slope] = horner_with_derivative(den, degree, next);
    if (!(std::norm(next_value) < std::norm(value))) break;  // |.|^2: no hypot
    p = next;
    value = next_value;
    slope = next_slope;
  }
  return {p, magnitude(value)};
}

}  // namespace

std::optional<ModalStepResponse> ModalStepResponse::simulate(const TransferFunction& tf,
                                                             std::span<const Complex> poles,
                                                             const StepResponseOptions& options) {
  Storage storage;
  return simulate(tf, poles, options, storage);
}

std::optional<ModalStepResponse> ModalStepResponse::simulate(const TransferFunction& tf,
                                                             std::span<const Complex> poles,
                                                             const StepResponseOptions& options, Storage& storage) {
  const Polynomial& num = tf.numerator();
  const Polynomial& den = tf.denominator();
  const int n = den.degree();
  const int m = num.is_zero() ? 0 : num.degree();
  if (!partial_fractions_apply(tf, poles)) return std::nullopt;

  const std::vector<double>& d = den.coefficients();
  const std::vector<double>& b = num.coefficients();
  const double y_final = b[0] / d[0];
  if (!std::isfinite(y_final)) return std::nullopt;

  // The decomposition of D alone (polished poles, p D'(p) and the poles' uncertainty),
  // kept in the storage: a second response over the same D and poles (a loop's output and
  // its control effort) reuses it.
  if (!storage.decomposition_matches(d, poles) && !storage.decompose(d, n, poles)) return std::nullopt;
  const double lead = d[static_cast<std::size_t>(n)];

  ModalStepResponse r;
  r.storage_ = std::move(storage);
  r.final_value_ = y_final;
  r.storage_.modes_.clear();
  const auto declined = [&]() -> std::optional<ModalStepResponse> {  // the arrays back to the caller
    storage = std::move(r.storage_);
    return std::nullopt;
  };
  double amplitude_sum = 0.0, y0 = y_final, pole_error = 0.0;
  for (std::size_t index = 0; index < r.storage_.representatives_.size(); ++index) {
    const Complex p = r.storage_.representatives_[index];
    const PoleTerm& term = r.storage_.pole_terms_[index];
    const Complex residue = divide(num.evaluate(p), term.denominator);
    const double weight = p.imag() > 0.0 ? 2.0 : 1.0;
    const Complex value = weight * residue;
    if (!std::isfinite(value.real()) || !std::isfinite(value.imag())) return declined();
    const double value_magnitude = magnitude(value);
    amplitude_sum += value_magnitude;
    // Moving a pole by dp changes its term w r e^{pt} by at most |w r| |dp| t e^{Re(p) t}
    // <= |w r| |dp| / (e |Re p|). Near-repeated poles make both |r| and dp large.
    pole_error += value_magnitude * term.uncertainty / (std::exp(1.0) * -p.real());
    y0 += value.real();
    const Cx pc{p.real(), p.imag()};
    const Cx slope = mul({value.real(), value.imag()}, pc), curvature = mul(slope, pc);
    r.storage_.modes_.push_back(Mode{p, value, {slope.re, slope.im}, {curvature.re, curvature.im}});
    r.slope_terms_ += magnitude(r.storage_.modes_.back().slope);
  }
  // The size every tolerance is relative to: |G(0)|, or for a response that returns to 0
  // the sum of the mode amplitudes, which bounds |y| from above (checked against the
  // sampled peak below).
  const double scale = y_final != 0.0 ? std::abs(y_final) : amplitude_sum;
  if (!(scale > 0.0)) return declined();  // G = 0
  const auto within_tolerances = [&](double size) {
    const double feedthrough = m == n ? b[n] / lead : 0.0;
    return amplitude_sum <= kMaxCancellation * size && pole_error <= kMaxPoleError * size &&
           std::abs(y0 - feedthrough) <= kIdentityTolerance * std::max(size, std::abs(feedthrough));
  };
  if (!within_tolerances(scale)) return declined();
  r.scale_ = scale;

  double horizon = options.horizon;
  if (!(horizon > 0.0)) {
    // sum_i A_i e^{sigma_i T} <= kTailBound |G(0)| when each of the M terms is below its
    // share: past T no overshoot, undershoot or extremum above the metrics' noise floor
    // can exist, so every metric is that of the infinite horizon.
    const double share = kTailBound * scale / static_cast<double>(r.storage_.modes_.size());
    horizon = 0.0;
    for (const Mode& mode : r.storage_.modes_) {
      horizon = std::max(horizon, std::log(std::abs(mode.value) / share) / -mode.pole.real());
    }
    if (!(horizon > 0.0)) {  // every mode is negligible from the start
      double slowest = std::numeric_limits<double>::infinity();
      for (const Mode& mode : r.storage_.modes_) slowest = std::min(slowest, -mode.pole.real());
      horizon = options.horizon_factor / slowest;
    }
  }
  r.sample(options, horizon, /*start_ladder=*/m >= 1);
  if (y_final == 0.0) {
    // The same tolerances relative to the signal's own size, its sampled peak (a lower
    // bound on max |y|): a response whose modes cancel to far below their amplitudes
    // goes to the clustered or the zero-order-hold path instead.
    double peak = 0.0;
    for (const double value : r.values()) peak = std::max(peak, std::abs(value));
    if (!(amplitude_sum <= kMaxZeroGainSpread * peak) || !within_tolerances(peak)) return declined();
  }
  return r;
}

namespace {

// The modes of one kind as structure-of-arrays for the recurrence z_i <- z_i f_i,
// f_i = e^{p_i h}, with value and slope coefficients v_i = w r_i, s_i = w r_i p_i. Real
// modes need a third of the arithmetic of complex ones. A mode whose z (or f) falls
// below kFlushToZero is removed (swap with the last live one): its term is under
// rounding from then on, and the loop stays out of subnormal arithmetic.
struct RealModes {
  // z, f, v, s: four arrays of `capacity` rounded up to even, in the caller's memory
  // (zeroed here).
  // Slots from `live` on stay zero, so the recurrence can take the modes two at a time
  // (a zero slot adds exactly 0 to either sum).
  double *z = nullptr, *f = nullptr, *v = nullptr, *s = nullptr;
  int live = 0;
  static std::size_t doubles(int capacity) { return 4 * static_cast<std::size_t>(capacity + (capacity & 1)); }
  // `memory`: doubles(capacity) of them, zeroed here.
  RealModes(int capacity, double* memory) {
    const std::size_t even = doubles(capacity) / 4;
    std::fill(memory, memory + 4 * even, 0.0);
    z = memory, f = z + even, v = f + even, s = v + even;
  }
  void add(double factor, double value, double slope) {
    z[live] = 1.0;
    f[live] = std::abs(factor) < kFlushToZero ? 0.0 : factor;
    v[live] = value;
    s[live] = slope;
    ++live;
  }
  void remove(int i) {
    --live;
    z[i] = z[live], f[i] = f[live], v[i] = v[live], s[i] = s[live];
    z[live] = f[live] = v[live] = s[live] = 0.0;
  }
};

struct ComplexModes {
  double *zr = nullptr, *zi = nullptr, *fr = nullptr, *fi = nullptr, *vr = nullptr, *vi = nullptr,
         *sr = nullptr, *si = nullptr;
  int live = 0;
  static std::size_t doubles(int capacity) { return 8 * static_cast<std::size_t>(capacity); }
  // `memory`: doubles(capacity) of them (eight arrays; a slot is written before it is read).
  ComplexModes(int capacity, double* memory) {
    zr = memory, zi = zr + capacity, fr = zi + capacity, fi = fr + capacity;
    vr = fi + capacity, vi = vr + capacity, sr = vi + capacity, si = sr + capacity;
  }
  void add(Complex factor, Complex value, Complex slope) {
    const bool negligible = std::abs(factor.real()) + std::abs(factor.imag()) < kFlushToZero;
    zr[live] = 1.0, zi[live] = 0.0;
    fr[live] = negligible ? 0.0 : factor.real(), fi[live] = negligible ? 0.0 : factor.imag();
    vr[live] = value.real(), vi[live] = value.imag();
    sr[live] = slope.real(), si[live] = slope.imag();
    ++live;
  }
  void remove(int i) {
    --live;
    zr[i] = zr[live], zi[i] = zi[live], fr[i] = fr[live], fi[i] = fi[live];
    vr[i] = vr[live], vi[i] = vi[live], sr[i] = sr[live], si[i] = si[live];
  }
};

}  // namespace

void ModalStepResponse::sample(const StepResponseOptions& options, double horizon, bool start_ladder) {
  const int count = static_cast<int>(storage_.modes_.size());
  const double scale = scale_;
  const double step_cap = horizon / options.modal_min_samples;
  int real_count = 0;
  for (const Mode& mode : storage_.modes_) real_count += mode.pole.imag() == 0.0 ? 1 : 0;
  // Per-mode arrays in the storage's scratch: the step limits, then the recurrences.
  const std::size_t limits = 4 * static_cast<std::size_t>(count);
  const std::size_t real_size = RealModes::doubles(real_count);
  storage_.scratch_.resize(
      std::max(storage_.scratch_.size(), limits + real_size + ComplexModes::doubles(count - real_count)));
  // Each mode limits the step until its amplitude falls below the inactive level, to
  // resolution / |p| while its amplitude a(t) is above options.modal_graded_amplitude
  // |G(0)|; a real mode below that to 2^j times as much once a(t) has fallen by 16^j more:
  // the cubic Hermite screen's error ~ a (h |p|)^4 / 384 then stays at its value at the
  // grade's start (~1.6e-8 |G(0)| for 1e-4) instead of falling with a, which no event
  // search needs. A real mode is monotone, and the 46,000-system comparison behind the
  // tests moved no metric beyond the tolerances (three of them by ~1e-5 points, events both
  // grids resolve differently); a pair's turning points would be skipped by coarser steps.
  double* const active_until = storage_.scratch_.data();
  double* const resolution_step = active_until + count;  // resolution / |p|, once per mode
  double* const graded_from = resolution_step + count;
  double* const grade_period = graded_from + count;
  // ln(graded / inactive): a graded mode reaches the grade that much earlier than it
  // goes inactive (one logarithm per mode, not two).
  const double grade_lead =
      options.modal_graded_amplitude > 0.0 ? std::log(options.modal_graded_amplitude / kInactiveAmplitude) : 0.0;
  for (int i = 0; i < count; ++i) {
    const double decay_rate = -storage_.modes_[i].pole.real();
    const double amplitude = magnitude(storage_.modes_[i].value);
    resolution_step[i] = options.resolution / magnitude(storage_.modes_[i].pole);
    const double ratio = amplitude / (kInactiveAmplitude * scale);
    const double log_ratio = ratio > 1.0 ? std::log(ratio) : 0.0;  // a mode at or below 1: never alive
    active_until[i] = log_ratio / decay_rate;
    const bool graded = options.modal_graded_amplitude > 0.0 && storage_.modes_[i].pole.imag() == 0.0;
    graded_from[i] = !graded                     ? std::numeric_limits<double>::infinity()
                     : log_ratio > grade_lead ? (log_ratio - grade_lead) / decay_rate
                                              : 0.0;
    grade_period[i] = kLn16 / decay_rate;
  }
  double next_change = 0.0;
  const auto allowed_step = [&](double t) {
    double smallest = std::numeric_limits<double>::infinity();
    int alive = 0, survivor = -1;
    next_change = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      if (t < active_until[i]) {
        double limit = resolution_step[i];
        if (t >= graded_from[i]) {  // 2^j, j the grades passed; the next one is a change
          const int grades = static_cast<int>(std::min((t - graded_from[i]) / grade_period[i], 60.0));
          limit *= static_cast<double>(std::uint64_t{1} << grades);  // exact: a power of two
          next_change = std::min(next_change, graded_from[i] + (grades + 1) * grade_period[i]);
        } else {
          next_change = std::min(next_change, graded_from[i]);  // infinite: not graded
        }
        smallest = std::min(smallest, limit);
        next_change = std::min(next_change, active_until[i]);
        ++alive;
        survivor = i;
      }
    }
    // One real mode left: y - G(0) is a single exponential from here on, monotone up to
    // the inactive modes (each below 1e-10 |G(0)|: whatever extremum they make is at the
    // metrics' noise floor, and any grid brackets it), so only the floor limits the step.
    // (A lone pair keeps the resolution step: its excursions between samples are screened
    // by cubic Hermite estimates, which a coarser step blunts.)
    if (alive == 1 && storage_.modes_[survivor].pole.imag() == 0.0) return step_cap;
    return std::min(step_cap, smallest);
  };

  double h = allowed_step(0.0);
  RealModes real(real_count, active_until + limits);
  ComplexModes pairs(count - real_count, active_until + limits + real_size);
  for (const Mode& mode : storage_.modes_) {
    if (mode.pole.imag() == 0.0) {
      real.add(std::exp(mode.pole.real() * h), mode.value.real(), mode.slope.real());
    } else {
      pairs.add(std::exp(mode.pole * h), mode.value, mode.slope);
    }
  }
  const std::size_t estimate = static_cast<std::size_t>(std::min<double>(
      options.max_samples, 2.0 + horizon / step_cap + 64.0 * count));
  // Written through a cursor into arrays grown geometrically (push_back's per-element
  // bookkeeping is a visible share of a ~300-sample loop) and never shrunk: reused
  // storage is neither reallocated nor cleared.
  std::vector<double>&out_times = storage_.times_, &out_values = storage_.values_, &out_slopes = storage_.slopes_;
  std::size_t size = 0;
  const auto ensure = [&](std::size_t needed) {
    if (needed <= out_times.size()) return;
    const std::size_t grown = std::max(needed, 2 * out_times.size());
    out_times.resize(grown);
    out_values.resize(grown);
    out_slopes.resize(grown);
  };
  ensure(estimate);
  const auto push = [&](double t, double value, double slope) {
    ensure(size + 1);
    out_times[size] = t;
    out_values[size] = value;
    out_slopes[size] = slope;
    ++size;
  };
  double largest = 0.0;  // max |y| over the samples the recurrence made
  // Advance every live mode by one step and store the sample at the new time. The order
  // of the additions is fixed by the mode order, so results depend only on the inputs.
  // Written with local pointers and accumulators: through the lambdas' captures the
  // compiler kept the sums in memory, a store-to-load round trip per mode and sample.
  const auto advance_and_push = [&](double t) {
    // Two partial sums per quantity (even and odd modes), added at the end: independent
    // chains, and the real modes go two at a time in one SSE2 register.
    Eigen::Array2d value_lanes = Eigen::Array2d::Zero(), slope_lanes = Eigen::Array2d::Zero();
    {
      double* const z = real.z;
      const double *const f = real.f, *const v = real.v, *const s = real.s;
      const int live = real.live;
      for (int i = 0; i < live; i += 2) {
        Eigen::Map<Eigen::Array2d> zz(z + i);
        zz *= Eigen::Map<const Eigen::Array2d>(f + i);
        value_lanes += Eigen::Map<const Eigen::Array2d>(v + i) * zz;
        slope_lanes += Eigen::Map<const Eigen::Array2d>(s + i) * zz;
      }
    }
    double value_even = value_lanes[0], value_odd = value_lanes[1];
    double slope_even = slope_lanes[0], slope_odd = slope_lanes[1];
    {
      double *const zr = pairs.zr, *const zi = pairs.zi;
      const double *const fr = pairs.fr, *const fi = pairs.fi, *const vr = pairs.vr, *const vi = pairs.vi,
                   *const sr = pairs.sr, *const si = pairs.si;
      const int live = pairs.live;
      for (int i = 0; i < live; ++i) {
        const double re = zr[i] * fr[i] - zi[i] * fi[i];
        const double im = zr[i] * fi[i] + zi[i] * fr[i];
        zr[i] = re;
        zi[i] = im;
        value_even += vr[i] * re;
        value_odd -= vi[i] * im;
        slope_even += sr[i] * re;
        slope_odd -= si[i] * im;
      }
    }
    const double value = final_value_ + (value_even + value_odd);
    largest = std::max(largest, std::abs(value));
    push(t, value, slope_even + slope_odd);
  };
  // Whether |G(0)| + sum |v_i z_i| (|re| + |im| for a pair: an upper bound of its modulus)
  // is below the largest |y| so far: then no later sample can exceed it.
  const auto peak_is_bounded = [&] {
    double bound = std::abs(final_value_);
    for (int i = 0; i < real.live; ++i) bound += std::abs(real.v[i] * real.z[i]);
    for (int i = 0; i < pairs.live; ++i) {
      bound += (std::abs(pairs.vr[i]) + std::abs(pairs.vi[i])) * (std::abs(pairs.zr[i]) + std::abs(pairs.zi[i]));
    }
    return bound < largest;
  };
  const auto flush = [&] {
    for (int i = real.live - 1; i >= 0; --i) {
      if (std::abs(real.z[i]) < kFlushToZero || real.f[i] == 0.0) real.remove(i);
    }
    for (int i = pairs.live - 1; i >= 0; --i) {
      if (std::abs(pairs.zr[i]) + std::abs(pairs.zi[i]) < kFlushToZero ||
          (pairs.fr[i] == 0.0 && pairs.fi[i] == 0.0)) {
        pairs.remove(i);
      }
    }
  };

  double t = 0.0;
  {
    const SignalJet start = at(0.0);
    push(t, start.value, start.slope);
  }
  // Geometric samples h/2^J .. h/2 before the first step: with relative degree >= 2 the
  // response leaves y(0) with zero slope, and a fast zero can make it dip (or pass a
  // level) and turn back inside the first step, where no sample slope would show it.
  // (An all-pole G starts like t^n toward G(0) and cannot turn back within a step of
  // resolution / max|p|: no ladder needed.)
  for (int j = start_ladder ? kStartLadder : 0; j >= 1; --j) {
    const double t_j = std::ldexp(h, -j);
    if (t_j >= horizon) continue;
    const SignalJet jet = at(t_j);
    push(t_j, jet.value, jet.slope);
  }
  for (int step = 0;; ++step) {
    if (t >= next_change) {
      const double allowed = allowed_step(t);
      while (2.0 * h <= allowed) {
        h *= 2.0;
        for (int i = 0; i < real.live; ++i) {  // e^{p 2h} = (e^{p h})^2
          real.f[i] *= real.f[i];
          if (std::abs(real.f[i]) < kFlushToZero) real.f[i] = 0.0;
        }
        for (int i = 0; i < pairs.live; ++i) {
          const double re = pairs.fr[i] * pairs.fr[i] - pairs.fi[i] * pairs.fi[i];
          pairs.fi[i] = 2.0 * pairs.fr[i] * pairs.fi[i];
          pairs.fr[i] = re;
          if (std::abs(pairs.fr[i]) + std::abs(pairs.fi[i]) < kFlushToZero) pairs.fr[i] = pairs.fi[i] = 0.0;
        }
      }
    }
    if (t + h >= horizon * (1.0 - 1e-12)) {  // land exactly on the horizon
      if (out_times[size - 1] >= horizon) break;
      const SignalJet end = at(horizon);
      push(horizon, end.value, end.slope);
      break;
    }
    t += h;
    advance_and_push(t);
    if ((step & 7) == 7) {
      flush();  // a mode below 1e-200 stays there: checking now and then suffices
      if (options.stop_once_peak_is_bounded && peak_is_bounded()) break;
    }
    if (static_cast<int>(size) >= options.max_samples) {
      throw std::runtime_error(fmt::format(
          "step response needs more than {} samples (horizon {:.6g} s)", options.max_samples, horizon));
    }
  }
  storage_.size_ = size;
}

bool ModalStepResponse::Storage::decomposition_matches(const std::vector<double>& den,
                                                       std::span<const Complex> poles) const {
  return decomposed_ && same_bits(decomposed_den_, den) && same_bits(decomposed_poles_, poles);
}

bool ModalStepResponse::Storage::decompose(const std::vector<double>& d, int n, std::span<const Complex> poles) {
  decomposed_ = false;
  // Representatives: real poles and the upper member of each conjugate pair.
  std::vector<Complex>& representatives = representatives_;
  representatives.clear();
  int lower = 0, upper = 0;
  for (const Complex& p : poles) {
    if (p.imag() > 0.0) ++upper, representatives.push_back(p);
    else if (p.imag() < 0.0) ++lower;
    else representatives.push_back(p);
  }
  if (lower != upper) return false;
  std::vector<double>& residuals = residuals_;  // |D| at each polished representative
  residuals.clear();
  for (Complex& p : representatives) {
    const PolishedPole polished = polish(d, n, p);
    // A pair whose Newton steps reach the real axis is a (near-)double real pole: its two
    // members are no longer one conjugate mode, and the clustered path takes it.
    if (p.imag() > 0.0 && !(polished.pole.imag() > 0.0)) return false;
    p = polished.pole;
    residuals.push_back(polished.residual);
  }
  all_poles_.clear();
  for (const Complex& p : representatives) {
    all_poles_.push_back(p);
    if (p.imag() > 0.0) all_poles_.push_back(std::conj(p));
  }
  const double lead = d[static_cast<std::size_t>(n)];
  pole_terms_.clear();
  for (std::size_t index = 0; index < representatives.size(); ++index) {
    const Complex p = representatives[index];
    // D'(p) = a_n prod_{j != i} (p - p_j), from the (polished) roots: accurate where the
    // coefficients span many decades.
    // (Products written out, as mul() does: std::complex's operator* guards NaN results
    // with a library call; the same arithmetic for finite values.)
    const Cx pc{p.real(), p.imag()};
    Cx product{lead, 0.0};
    bool self_skipped = false;
    for (const Complex& q : all_poles_) {
      if (!self_skipped && std::norm(q - p) <= 1e-24 * std::norm(p)) {  // |q - p| <= 1e-12 |p|
        self_skipped = true;
        continue;
      }
      product = mul(product, Cx{p.real() - q.real(), p.imag() - q.imag()});
    }
    if (!self_skipped) return false;
    const Cx denominator = mul(pc, product);
    // A computed pole is uncertain by ~ max(|D(p)|, rounding of D near p) / |D'(p)|.
    const double pole_magnitude = magnitude(p);
    double rounding = 0.0, power = 1.0;
    for (int i = 0; i <= n; ++i, power *= pole_magnitude) rounding += std::abs(d[static_cast<std::size_t>(i)]) * power;
    rounding *= 4.0 * n * std::numeric_limits<double>::epsilon();
    pole_terms_.push_back(PoleTerm{{denominator.re, denominator.im},
                                   std::max(residuals[index], rounding) / magnitude(Complex(product.re, product.im))});
  }
  decomposed_den_ = d;
  decomposed_poles_.assign(poles.begin(), poles.end());
  decomposed_ = true;
  return true;
}

ModalStepResponse::Storage ModalStepResponse::release_storage() && { return std::move(storage_); }

bool ModalStepResponse::slope_is_rounding(int k) const {
  constexpr double kUlps = 16.0 * std::numeric_limits<double>::epsilon();
  const double slope = std::abs(storage_.slopes_[static_cast<std::size_t>(k)]);
  if (slope > kUlps * slope_terms_) return false;  // above the bound at t = 0, the largest
  const double t = storage_.times_[static_cast<std::size_t>(k)];
  double terms = 0.0;
  for (const Mode& mode : storage_.modes_) {
    const double exponent = mode.pole.real() * t;
    if (exponent >= kFlushExponent) terms += std::abs(mode.slope) * std::exp(exponent);
  }
  return slope <= kUlps * terms;
}

SignalJet ModalStepResponse::at(double t) const {
  SignalJet jet{final_value_, 0.0, 0.0};
  for (const Mode& mode : storage_.modes_) {
    const double exponent = mode.pole.real() * t;
    if (exponent < kFlushExponent) continue;  // below 1e-200: under rounding, see above
    const double decay = std::exp(exponent);
    double re = decay, im = 0.0;
    if (mode.pole.imag() != 0.0) {
      const double angle = mode.pole.imag() * t;
      re = decay * std::cos(angle);
      im = decay * std::sin(angle);
    }
    jet.value += mode.value.real() * re - mode.value.imag() * im;
    jet.slope += mode.slope.real() * re - mode.slope.imag() * im;
    jet.curvature += mode.curvature.real() * re - mode.curvature.imag() * im;
  }
  return jet;
}

}  // namespace ctrlsweep
