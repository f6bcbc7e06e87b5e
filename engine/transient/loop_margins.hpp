#pragma once
// Robustness of a SISO loop under negative unity feedback, from its open loop
// L(s) = N(s)/D(s): S = 1/(1+L), T = L/(1+L), closed-loop characteristic polynomial D + N.
// The conventions are MATLAB's allmargin/margin (python-control's stability_margins is a
// second reading), with the departures marked below.
//
//   gain_margin_db      20 log10(1/|L(jw)|) at the phase crossover whose margin is closest
//                       to 0 dB (MATLAB margin: min |log GM|; ties go to the lower frequency).
//                       Negative when |L| > 1 there: stability is lost by lowering the gain.
//                       +inf when there is no phase crossover.
//   phase_crossover_frequency
//                       rad/s, where that margin is read; NaN when there is none. Phase
//                       crossovers: w > 0 with Im L(jw) = 0 and Re L(jw) < 0; w = 0 when
//                       L(0) is finite and negative (an integrator's L(0) is not: unlike
//                       MATLAB, which lists GM = 0 at w = 0 for L ~ -k/s^2, its limit is not
//                       a crossover here); w = +inf when L is biproper with L(inf) < 0 (the
//                       gain that makes 1 + k L(inf) = 0 sends a closed-loop pole through
//                       infinity). A phase that only tends to -180 deg is no crossover.
//   phase_margin_deg    180 + angle L(jwc), wrapped as MATLAB does to [-180, 180)
//                       (mod(angle, 360) - 180: L(jwc) = +1 gives -180), at the gain
//                       crossover with the smallest |PM| (ties: lower frequency). +inf when
//                       |L(jw)| never crosses 1. Gain crossovers are the w > 0 where
//                       |L(jw)| = 1 (|L(0)| = 1 alone is no crossover, as in python-control).
//                       When |L(jw)| = 1 at every w (a unit all-pass or L = +-1), the
//                       crossover is where |1 + L| is smallest (MATLAB: the peak of S).
//   gain_crossover_frequency
//                       rad/s, that crossover; NaN when none (+inf for an all-pass whose
//                       point nearest -1 is L(inf) = -1).
//   delay_margin        s, the smallest over all gain crossovers of PM_rad / wc, with 2 pi
//                       added to a negative PM (MATLAB's rule for each crossover in
//                       allmargin; a PM within sqrt(eps) rad below zero counts as zero, so
//                       the rule does not depend on the time unit). The smallest, not the one
//                       at the reported gain crossover (MATLAB's margin pairs it with the
//                       PM): the first delay that puts a closed-loop pole on the axis. 0 when
//                       the loop is stable and |L(inf)| >= 1 (any delay destabilises,
//                       MATLAB's contribution from infinity); +inf with no gain crossover. As
//                       in MATLAB it is computed whether or not the loop is stable: for an
//                       unstable loop it is no robustness figure (read closed_loop_stable).
//   sensitivity_peak    ||S||inf = sup over w >= 0 of |S(jw)| (w = 0 and w -> inf included),
//                       absolute, not dB. +inf when the closed loop is not stable (the H-inf
//                       norm of an unstable system is infinite).
//   complementary_sensitivity_peak
//                       ||T||inf, the same for T.
//   closed_loop_stable  every root p of D + N in the open left half-plane, as pole_metrics'
//                       `stable`, except that Re p within 1e-12 |p| of zero counts as on the
//                       axis (an exact axis root, as at the gain limit, comes out of the QR
//                       at Re p ~ +-1e-17 |p|). A constant nonzero D + N (a static loop) is
//                       stable; a loop with 1 + L(inf) = 0 (D + N loses degree: the closed
//                       loop is improper) or 1 + L = 0 identically is not.
//
// Exact, with no frequency grid: with x = w^2 and p(jw) = E_p(x) + j w O_p(x),
// L(jw) = N(jw) conj(D(jw)) / |D(jw)|^2 and N conj(D) = R(x) + j w I(x), with
// R = E_N E_D + x O_N O_D and I = O_N E_D - E_N O_D. Phase crossovers are the positive
// roots of I with R < 0, gain crossovers the positive roots of |N|^2 - |D|^2 (both
// polynomials in x, by magnitude_squared), the peaks of |S|^2 = |D|^2/|D+N|^2 and
// |T|^2 = |N|^2/|D+N|^2 are at w = 0, at w -> inf or at a positive root of the slope
// numerator P'Q - PQ'; all roots by real_roots_in (bracketed, nothing missed between
// samples). The values at those frequencies (|L|, its phase, |S|, |T|) come from N(jw) and
// D(jw) by Horner's rule: |p|^2 as a polynomial in x cancels where it is small. Roots of
// even multiplicity (a touch of |L| = 1 or of the real axis without a crossing) count only
// where the polynomial vanishes exactly. Where L(jw) is real at every w (L a function of
// s^2, or constant) I vanishes identically; the gain margin closest to
// 0 dB over the frequencies with L < 0 is then at w = 0, w = inf, a root of |N|^2 - |D|^2
// or a stationary point of |L|. Frequency is normalised first by a power of two near the
// geometric mean of the nonzero roots of D + N (of D, then N, where that is undefined),
// exact in binary, so a loop at 1e-3 or 1e4 rad/s is measured as at 1 rad/s.
//
// Requires a proper L (InputError otherwise). Cost: a few root searches on polynomials of
// degree < 2 deg D in x, and the roots of D + N unless the caller gives them (about 5 µs
// of a 7th-order controller_design point: docs/benchmarks.md).

#include <complex>
#include <span>

#include "engine/models/transfer_function.hpp"

namespace ctrlsweep {

struct LoopMargins {
  double gain_margin_db = 0.0;                  // +inf when no phase crossover (stored as NULL)
  double phase_crossover_frequency = 0.0;       // rad/s; NaN when none, +inf at w = inf
  double phase_margin_deg = 0.0;                // +inf when |L| never crosses 1
  double gain_crossover_frequency = 0.0;        // rad/s; NaN when none
  double delay_margin = 0.0;                    // s; +inf when no gain crossover
  double sensitivity_peak = 0.0;                // ||S||inf, absolute; +inf when unstable
  double complementary_sensitivity_peak = 0.0;  // ||T||inf, absolute; +inf when unstable
  bool closed_loop_stable = false;
};

LoopMargins loop_margins(const TransferFunction& open_loop);
// The same with the closed loop's poles, the roots of D + N, already computed by the
// caller (a design knows them): they decide closed_loop_stable instead of a root search.
LoopMargins loop_margins(const TransferFunction& open_loop, std::span<const std::complex<double>> closed_loop_poles);

}  // namespace ctrlsweep
