#include "engine/disturbance/didf_design.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/disturbance/oscillation_estimate.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep::disturbance {
namespace {

using C = std::complex<double>;

TEST(DidfDesign, ExampleOneIsExactWithBothMethods) {
  // G(j100) = 0.5 - 0.5j, N = -1 - j, N_d = -2 - j.
  const FeedbackLoop loop = scenario_loop("didf_ex1", 1.0);
  for (auto method : {CoefficientDesign::kMath, CoefficientDesign::kNyquist}) {
    const DidfCoefficients c = design_didf_coefficients(loop, 100.0, 1.0, method);
    EXPECT_NEAR(std::abs(c.plant_response - C(0.5, -0.5)), 0.0, 1e-15);
    EXPECT_NEAR(std::abs(c.n - C(-1.0, -1.0)), 0.0, 1e-14);
    EXPECT_NEAR(c.kp, -2.0, 1e-14);
    EXPECT_NEAR(c.kq, -1.0, 1e-14);
  }
  // kp, kq scale with 1/l^2 for the same N_d.
  const DidfCoefficients half = design_didf_coefficients(loop, 100.0, 0.5, CoefficientDesign::kMath);
  EXPECT_NEAR(half.kp, -8.0, 1e-13);
}

TEST(DidfDesign, ExampleTwoReferenceValuesAtThePrintedGain) {
  // G_n(j pi) ~ -12.9309 - 7.7208j, N_d ~ -0.94299 - 0.03404j for the printed kc = 50.
  const FeedbackLoop loop = scenario_loop("didf_ex2", 50.0);
  const DidfCoefficients m = design_didf_coefficients(loop, std::numbers::pi, 1.0, CoefficientDesign::kMath);
  const DidfCoefficients n = design_didf_coefficients(loop, std::numbers::pi, 1.0, CoefficientDesign::kNyquist);
  EXPECT_NEAR(m.open_loop_response.real(), -12.9309, 1e-4);
  EXPECT_NEAR(m.open_loop_response.imag(), -7.7208, 1e-4);
  EXPECT_NEAR(m.n_d.real(), -0.94299, 1e-5);
  EXPECT_NEAR(m.n_d.imag(), -0.03404, 1e-5);
  EXPECT_NEAR(std::abs(m.n_d - n.n_d), 0.0, 1e-14);  // the two methods are identical
  EXPECT_FALSE(loop.nominal_stable());
}

TEST(DidfDesign, RejectsBadArguments) {
  const FeedbackLoop loop = scenario_loop("didf_ex1", 1.0);
  EXPECT_THROW(design_didf_coefficients(loop, -1.0, 1.0, CoefficientDesign::kMath), InputError);
  EXPECT_THROW(design_didf_coefficients(loop, 100.0, 0.0, CoefficientDesign::kMath), InputError);
  EXPECT_THROW(design_didf_coefficients(loop, 100.0, std::nan(""), CoefficientDesign::kMath), InputError);
}

TEST(DidfDesign, AddInjectionPutsTheDesignedLoopOnTheBoundaryAtW0) {
  // With u = v + d + u_d the loop gain is (1 + N_d) G_n and N = -1/G_n(jw0): the ideal
  // locus crosses the imaginary axis at w0 exactly when l = 1 (N_d(1) is the design).
  const FeedbackLoop loop = scenario_loop("didf_ex1", 1.0);
  std::vector<double> grid;
  for (int i = 0; i <= 100; ++i) grid.push_back(0.5 + i * 0.01);
  const RootLocusResult add = didf_root_locus(loop, -2.0, -1.0, 100.0, Injection::kAdd,
                                              PhaseShifter::kAllpass, grid);
  ASSERT_TRUE(add.ideal_crossing.has_value());
  EXPECT_NEAR(add.ideal_crossing->l, 1.0, 1e-9);
  EXPECT_NEAR(add.ideal_crossing->frequency, 100.0, 1e-6);
  // The real all-pass realization has the same boundary point (H(j w0) = j exactly).
  ASSERT_TRUE(add.real_crossing.has_value());
  EXPECT_NEAR(add.real_crossing->l, 1.0, 1e-6);
  // Subtract keeps the loop stable over the same range.
  const RootLocusResult subtract = didf_root_locus(loop, -2.0, -1.0, 100.0, Injection::kSubtract,
                                                   PhaseShifter::kAllpass, grid);
  EXPECT_FALSE(subtract.ideal_crossing.has_value());
  for (const auto& p : subtract.points) EXPECT_LT(p.ideal_max_real, 0.0);
}

}  // namespace
}  // namespace ctrlsweep::disturbance

namespace ctrlsweep::disturbance {
namespace {

TEST(DidfDesign, SimulatedOscillationFollowsTheRealShifterRoot) {
  // Injection add, designed kp, kq = -2, -1: the loop crosses the boundary at l = 1. At
  // l = 1.02 the dithered simulation (excited by a unit step reference, no disturbance)
  // grows at the rate and frequency of the real-shifter root; the ideal-j describing
  // function overestimates both.
  const FeedbackLoop loop = scenario_loop("didf_ex1", 1.0);
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  ScenarioRun run = build_scenario_run(
      scenario, scenario.schema.resolve({{"method", "didf"}, {"design", "manual"}, {"kp", "-2"},
                                         {"kq", "-1"}, {"l", "1.02"}, {"injection", "add"},
                                         {"A_d", "0"}, {"r", "1"}},
                                        "didf_ex1"));
  run.options.keep_trace = true;
  SolverWorkspace workspace;
  const SimulationResult result = workspace.run(ClosedLoopModel(run.experiment), run.options);
  ASSERT_EQ(result.status, RunStatus::kOk) << result.message;
  const OscillationEstimate simulated = estimate_oscillation(result.trace, 0.2);
  const RootLocusResult locus =
      didf_root_locus(loop, -2.0, -1.0, 100.0, Injection::kAdd, PhaseShifter::kAllpass, {1.02});
  const auto rightmost = [](const std::vector<C>& roots) {
    return *std::max_element(roots.begin(), roots.end(), [](C a, C b) { return a.real() < b.real(); });
  };
  const C real = rightmost(locus.points[0].real_roots);
  const C ideal = rightmost(locus.points[0].ideal_roots);
  EXPECT_NEAR(simulated.frequency, std::abs(real.imag()), 0.002 * std::abs(real.imag()));
  EXPECT_NEAR(simulated.growth_rate, real.real(), 0.002 * real.real());
  EXPECT_GT(ideal.real(), 1.2 * real.real());  // the ideal-j prediction is off the boundary
}

}  // namespace
}  // namespace ctrlsweep::disturbance
