#pragma once
// The engine's numerical version. It enters every sweep point's stable key, so results
// computed by engines that may differ numerically are never mixed: bump it whenever a
// change can alter any stored metric (a solver default, a metric definition, a design).
// 2: transient step metrics by partial fractions on a mode-adaptive grid; exact
//    frequency metrics; undershoot below 1e-9 of the final value counts as none.
// 3: bandwidth at exactly -3 dB below the DC gain (MATLAB's definition), not at half
//    power (-3.0103 dB).
// 4: polynomial roots by the Francis QR iteration on the companion matrix's own
//    Hessenberg form; the step response's mode sums in two partial sums; a sample slope
//    at rounding level is no sign change for the extremum search. Metrics differ from
//    version 3 at rounding level only.
// 5: the modal grid's floor 16 samples per horizon instead of 128, and only the floor
//    once a single real mode is alive; the QR's bulge columns rescaled only where their
//    squares could underflow; complex quotients by Smith's method. Metrics differ from
//    version 4 by at most ~2e-10 (relative, or percentage points).
// 6: the frequency metrics' root finder bisects (in log scale, from a lower bound of the
//    roots) where Newton does not halve its steps: high-order designs (CRA of order 16-20
//    with alpha above ~3.3) had bandwidths wrong by up to three orders of magnitude; the
//    search interval's bound rounded up to a power of two. Elsewhere the frequency
//    metrics differ from version 5 at rounding level (bandwidth ~4e-15, peak < 6e-8 dB).
//    The modal grid grades a real mode's step below 1e-4 |G(0)|, and every turning point
//    whose Hermite estimate is within 2e-4 of the best is solved (not only the best):
//    step metrics move by rounding where no event was mis-ranked, and some overshoots
//    and undershoots by up to ~0.02 percentage points where one was (toward the dense
//    reference).
// 7: real, negative roots that the coefficients separate (proven by sign changes at
//    break points from the Newton polygon of one or two Graeffe squarings) are solved by
//    bracketed Newton instead of the QR iteration (numerics/separated_real_roots.hpp; closer to
//    the exact roots than the QR for 98 % of 372,811 tested roots); the bracketed Newton
//    returns once its step falls below rounding instead of bisecting from the far end,
//    and a bracket from 0 starts at the estimate |c_0 / c_1| of the smallest root (4.6
//    instead of 12 steps per bandwidth on the Butterworth-6 ratio sweep). Metrics differ
//    from version 6 by at most ~1e-10 (relative, or percentage points) over 49,030
//    systems; bandwidths by ~3e-15, resonant peaks by ~4e-14 dB.

// 8: step responses that the single residues cannot carry (repeated or clustered poles,
//    large residues, G(0) = 0) by partial fractions over clusters of poles (confluent
//    divided differences, engine/transient/clustered_step_response.hpp) on the modal
//    path's adaptive grid, instead of the zero-order hold, whose initial grid was capped
//    at 4,096 samples (a slow pole beside an oscillation ~500 times faster had steps
//    longer than its period: overshoots missed, 48.88 % reported for 49.49 %); the hold
//    path, still the last resort, brackets every event or refuses, and is exact between
//    samples (a matrix exponential, not a Taylor step); both run on the system with time
//    normalised by a power of two (time scales 1e-9..1e9 agree to 1e-10). settling_min
//    and settling_max include the limit y_final (a monotone final approach has it as its
//    bound, not the value at the horizon's end: up to 2e-6 higher). The QR runs on the
//    polynomial scaled by a power of two to roots of order one (at time scales of 1e-3 and
//    below its roots had lost up to 1e-5), and its roots are polished by Aberth steps
//    where their backward error exceeds n eps (a CDM order-20 design's poles 1e-14
//    instead of 2e-10 off). Modal-path points whose poles the QR found (a third of
//    cra_100k) move by up to ~1e-10 relative (1e-7 of a 1e-6 % overshoot); those whose
//    poles the separated-roots Newton found are bit for bit as in version 7 apart from
//    settling_max/min. adaptive_indirect's default rtol is 1e-7 (its attenuation was up
//    to 0.021 dB off at 1e-6).

// 9: every point with a loop stores its loop metrics (gain, phase and delay margins with
//    their crossover frequencies, the peaks of S and T; engine/transient/loop_margins.hpp)
//    and the disturbance family its plant and controller as text; the transient family
//    holds controller_design's columns. The disturbance loop's realizations are balanced
//    (a diagonal similarity by powers of two; the exact path balances its whole loop
//    matrix too): canonical forms of user plants with poles far from 1 rad/s gave the
//    exact path wrong residuals or non-finite states ((s + 1e3)^4, an integrator beside a
//    resonance at 2.5e4 rad/s). On the papers' loops the exact path's metrics move by at
//    most ~3e-13 relative (effort_rms 7e-11), the integrated methods' by up to ~6e-6
//    relative (their error control sees other state coordinates; within their
//    tolerances). The transient and Pendubot metrics are bit for bit as in version 8.

// 10: a step response with G(0) = 0 (controller_design's control effort around a plant
//    with an integrator) takes the modal path, measured against its sampled peak, where
//    it went through the clustered partial fractions; a pair whose polishing reaches the
//    real axis leaves the modal path. The real-root search starts Newton from a model of
//    each piece and stops the derivatives' roots a Newton step early (the roots asked for stay at full
//    precision), so frequency metrics and loop metrics may move in their last bits. The
//    closed-loop poles of a state-feedback design (the Pendubot's included) come from a
//    Hessenberg reduction and the engine's own QR instead of Eigen's general solver, and
//    Ackermann's gain from n vector-matrix products instead of phi(A). The Diophantine
//    refinement ends at a correction below the rounding of the solution's largest entry.
//    Measured against version 9 on the shipped specs: the transient specs bit for bit
//    apart from one row of cra_theorem2_families (bandwidth 6e-16, resonant_peak_db 4e-12
//    relative: a peak of 0.005 dB); controller_design's peak_control_effort and loop
//    metrics within 3e-15 relative; the Pendubot's gains within 3e-15, its step metrics
//    within ~1e-11 (3e-11 percentage points of overshoot: the placed poles themselves are
//    only that exact, max_pole_error ~1e-11).

// 11: the linear loops at a constant disturbance frequency take exact paths by default:
//    afc_known and afc_fixed as time-invariant loops in their regressor's rotating frame,
//    the dithered didf by its one-period map (engine/disturbance/exact_periodic_run.cpp).
//    Their metrics move from dopri5's rtol-1e-6 values to the exact ones: on the shipped
//    specs didf within 1e-5 relative (3e-5 on the amplifying corners of
//    didf_ex1_kp_kq_map), the AFCs' residuals within 7e-5 relative where they are well
//    above the integrator's resolution; where an AFC cancels below it (hdd_servo_runout at
//    w_d = w0) the residual that read 0 (-inf dB) is now resolved (7e-10, -176 dB): the
//    exact paths sum the window's integrals over the window instead of differencing two
//    running totals (none and didf_averaged: last bits). adaptive_indirect, adaptive_pll
//    and the non-constant profiles give bit-identical rows to version 10, and the
//    transient family's rows are bit for bit as in version 10.

#include <string_view>

namespace ctrlsweep {

inline constexpr std::string_view kEngineVersion = "11";

}  // namespace ctrlsweep
