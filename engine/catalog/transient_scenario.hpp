#pragma once
// The `transient` scenario: one closed loop G(s) = a_0 / P(s) per point,
// designed by CRA, CDM, dominant poles, from a base polynomial, or given outright, then
// k-scaled (Theorem 1: pulsatance, Theorem 2: ratio), simulated exactly and measured.
//
// Parameters (see `ctrlsweep scenarios`): design (cra|cdm|dominant|scaled|poly; the
// sweep's methods axis), order, alpha, tau, gamma, poles, base, den, num, scaling, k.
//   cra       Kim-Keel-Bhattacharyya ratios from alpha, then tau
//   cdm       stability indices gamma (default Manabe's standard form), then tau
//   dominant  monic polynomial with the given poles; default -1+-1j, -9, -10, -11, ...
//             (the Pendubot's for order 4)
//   scaled    a base example polynomial (or den), k-scaled
//   poly      den (and optionally num) exactly as given
// Every design is then k-scaled (k = 1: unchanged). The numerator is a_0 of the final
// polynomial (unit DC gain) unless `num` is given (poly only, k = 1). Parameters a design
// does not use are ignored (so one spec can fix tau for cra, cdm and dominant alike);
// they still enter the point key.
// Failure words: `unstable` (a pole in the closed right half-plane; pole columns filled).

#include <complex>
#include <memory>
#include <string_view>
#include <string>
#include <vector>

#include <optional>

#include "engine/catalog/point_model_cache.hpp"
#include "engine/controller/output_feedback.hpp"
#include "engine/controller/state_feedback.hpp"
#include "engine/numerics/polynomial.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "engine/scenario/scenario.hpp"

namespace ctrlsweep {

// The largest order n a design (cra, cdm, dominant) accepts from a sweep spec or the
// command line. CRA coefficients grow like alpha^(i (n - i) / 2) (order 70 spans ~1e240),
// and beyond ~20 the designs' poles and responses are conditioned by more than double
// precision resolves; the limit also bounds what one point can cost.
inline constexpr int kMaxDesignOrder = 20;

std::unique_ptr<Scenario> make_transient_scenario();

// The result columns of the transient family (transient and controller_design), in
// table order: v_transient's.
std::vector<ResultColumn> transient_family_columns();

// P(s) highest power first, 10 significant digits, comma separated (the `polynomial`
// column's text).
std::string join_highest_first(const Polynomial& p);

// The pieces of a transient-family row that transient and controller_design share:
// the columns that describe the closed loop's P(s) (order, alpha and tau where the
// coefficients have one sign, polynomial, the Lipatov-Sokolov conditions, stable,
// max_real_part, min_damping_ratio), returning whether every pole is stable;
bool set_polynomial_columns(CellRow& row, const Polynomial& p, const std::vector<std::complex<double>>& poles);
// the step and frequency columns of the reference response;
void set_analysis_columns(CellRow& row, const TransientAnalysis& analysis);
// and a stored trace of y (step_trace, downsampled).
void append_step_trace(PointTrace& trace, const TransferFunction& tf, int max_samples);

// One thread's reusable memory for the points of either transient-family scenario.
struct TransientWorkspace final : ScenarioWorkspace {
  TransientAnalysisWorkspace analysis;
  // controller_design's plant, and its half of the last output- or state-feedback design
  // (reused while the plant and the design options repeat).
  PointModelCache plant;
  std::optional<OutputFeedbackDesigner> output_designer;
  std::optional<StateFeedbackDesigner> state_designer;
};

// The schema entries of the target's parameters that both scenarios take (alpha, tau,
// gamma, poles, scaling, k); std::logic_error for any other name.
ParameterSpec target_parameter(std::string_view name);
// Whether a target design reads a parameter (false: CRA's alpha for CDM).
bool target_uses_parameter(std::string_view design, std::string_view parameter);

// The named example polynomials of the CRA paper (ex1_4th, butterworth6, chebyshev7,
// arbitrary5). Throws InputError for any other name.
Polynomial transient_base_polynomial(std::string_view name);

}  // namespace ctrlsweep
