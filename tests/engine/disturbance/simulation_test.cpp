#include "engine/disturbance/simulation.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "engine/common/input_error.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep::disturbance {
namespace {

SimulationResult simulate(const std::string& scenario_name,
                          std::vector<std::pair<std::string, std::string>> sets, bool trace = false) {
  const DisturbanceScenario& scenario = find_disturbance_scenario(scenario_name);
  ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve(sets, scenario.name));
  run.options.keep_trace = trace;
  SolverWorkspace workspace;
  return workspace.run(ClosedLoopModel(run.experiment), run.options);
}

TEST(DisturbanceSimulation, NoneGivesTheBaselineAmplitude) {
  const SimulationResult r = simulate("didf_ex1", {{"method", "none"}});
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  const double baseline = std::abs(100.0 / std::complex<double>(200.0, 100.0));  // 0.4472
  EXPECT_NEAR(r.metrics.baseline_amplitude, baseline, 1e-12);
  EXPECT_NEAR(r.metrics.residual_amplitude, baseline, 1e-3 * baseline);
}

TEST(DisturbanceSimulation, CvodeMatchesTheExactMatrixExponentialSolution) {
  // Loop with method none: x' = -100 x + 100 (v + d), v = e = -x (G = 100/(s+100), K = 1),
  // d = A cos(w t + phi0) from an exact oscillator: X' = M X with X = [x, cos, sin].
  const double w = 100.0, amplitude = 1.0, phi0 = 0.3;
  const SimulationResult r = simulate(
      "didf_ex1",
      {{"method", "none"}, {"phi_d", "0.3"}, {"rtol", "1e-8"}, {"atol", "1e-12"}, {"integrator", "adams"}},
      true);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
  Eigen::Matrix3d m;
  m << -200.0, 100.0 * amplitude, 0.0, 0.0, 0.0, -w, 0.0, w, 0.0;
  const Eigen::Vector3d x0(0.0, std::cos(phi0), std::sin(phi0));
  double worst = 0.0, scale = 0.0;
  for (const TraceSample& s : r.trace) {
    const Eigen::Vector3d x = (m * s.t).exp() * x0;
    worst = std::max(worst, std::abs(s.e - (-x(0))));
    scale = std::max(scale, std::abs(x(0)));
  }
  EXPECT_LT(worst, 10.0 * (1e-8 * scale + 1e-12));
}

TEST(DisturbanceSimulation, AveragedModelAgreesWithTheDitheredOneForModerateGains) {
  const SimulationResult dithered = simulate("didf_ex1", {{"method", "didf"}});
  const SimulationResult averaged = simulate("didf_ex1", {{"method", "didf_averaged"}});
  ASSERT_EQ(dithered.status, RunStatus::kOk);
  ASSERT_EQ(averaged.status, RunStatus::kOk);
  EXPECT_NEAR(dithered.metrics.residual_amplitude, averaged.metrics.residual_amplitude,
              0.02 * averaged.metrics.residual_amplitude);
  // The designed coefficients roughly halve the baseline.
  EXPECT_LT(averaged.metrics.residual_amplitude, 0.6 * averaged.metrics.baseline_amplitude);
  EXPECT_GT(averaged.metrics.residual_amplitude, 0.4 * averaged.metrics.baseline_amplitude);
}

TEST(DisturbanceSimulation, ManualCoefficientsCutTheResidualByMoreThanTwenty) {
  const SimulationResult r =
      simulate("didf_ex1", {{"method", "didf"}, {"design", "manual"}, {"kp", "-100"}, {"kq", "-3"}});
  ASSERT_EQ(r.status, RunStatus::kOk);
  EXPECT_LT(r.metrics.residual_amplitude, r.metrics.baseline_amplitude / 20.0);
}

TEST(DisturbanceSimulation, AddInjectionWithDesignedCoefficientsGrowsWithoutBound) {
  // On the stability boundary at w0 the disturbance resonates: the residual grows
  // roughly in proportion to the horizon instead of settling.
  const SimulationResult short_run = simulate("didf_ex1", {{"method", "didf_averaged"}, {"injection", "add"}});
  const SimulationResult long_run =
      simulate("didf_ex1", {{"method", "didf_averaged"}, {"injection", "add"}, {"horizon", "2"}});
  ASSERT_EQ(short_run.status, RunStatus::kOk);
  EXPECT_GT(short_run.metrics.residual_amplitude, 10.0 * short_run.metrics.baseline_amplitude);
  EXPECT_GT(long_run.metrics.residual_amplitude, 1.7 * short_run.metrics.residual_amplitude);
}

TEST(DisturbanceSimulation, KnownFrequencyAfcCancelsWithinAFewTimeConstants) {
  const SimulationResult r = simulate("didf_ex1", {{"method", "afc_known"}});
  ASSERT_EQ(r.status, RunStatus::kOk);
  EXPECT_LT(r.metrics.residual_amplitude, 0.01 * r.metrics.baseline_amplitude);
  const double tau_a = 4.0 * 3.14159265358979 / 100.0;
  EXPECT_LT(r.metrics.convergence_time, 6.0 * tau_a);
}

class FrequencyLock : public ::testing::TestWithParam<const char*> {};

TEST_P(FrequencyLock, LocksOntoADisturbanceTwentyPercentAway) {
  for (const char* w_d : {"80", "120"}) {
    const SimulationResult r = simulate("didf_ex1", {{"method", GetParam()}, {"w_d", w_d}, {"horizon", "2"}});
    ASSERT_EQ(r.status, RunStatus::kOk) << r.message;
    EXPECT_NEAR(r.metrics.w_hat_final, std::stod(w_d), 0.01 * std::stod(w_d)) << "w_d = " << w_d;
    EXPECT_LT(r.metrics.residual_amplitude, 0.1 * r.metrics.baseline_amplitude) << "w_d = " << w_d;
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, FrequencyLock, ::testing::Values("adaptive_pll", "adaptive_indirect"));

TEST(DisturbanceSimulation, FixedFrequencyAfcFailsOffDesign) {
  const SimulationResult r = simulate("didf_ex1", {{"method", "afc_fixed"}, {"w_d", "120"}});
  EXPECT_GT(r.metrics.residual_amplitude, 0.5 * r.metrics.baseline_amplitude);
}

TEST(DisturbanceSimulation, PrintedExampleTwoGainIsUnstableNominal) {
  const SimulationResult r = simulate("didf_ex2", {{"kc", "50"}});
  EXPECT_EQ(r.status, RunStatus::kUnstableNominal);
  EXPECT_NE(r.message.find("2.466"), std::string::npos) << r.message;
  EXPECT_EQ(simulate("didf_ex2", {{"method", "none"}}).status, RunStatus::kOk);  // kc = 5
}

TEST(DisturbanceSimulation, EveryIntegratorAgreesWithTheExactPath) {
  // auto picks the exact matrix-exponential path for these LTI loops; the SUNDIALS
  // integrators and dopri5 solve the same loops as ODEs. kp = -100 and the derivative shifter (a pole
  // at 10 w0 with gain 10) make the loop stiff; Dormand-Prince still gets through.
  struct Case {
    std::vector<std::pair<std::string, std::string>> sets;
    std::vector<const char*> integrators;
  };
  const std::vector<Case> cases = {
      {{{"method", "didf_averaged"}}, {"adams", "bdf", "erk", "dopri5"}},
      {{{"method", "none"}, {"r", "0.5"}}, {"adams", "bdf", "erk", "dopri5"}},
      {{{"method", "didf_averaged"}, {"design", "manual"}, {"kp", "-100"}, {"kq", "-3"}}, {"adams", "bdf", "erk", "dopri5"}},
      // Stiff and a long step (dt = 3.9 ms at w_d = 50): the exact integrals' hard case.
      {{{"method", "didf_averaged"}, {"design", "manual"}, {"kp", "-100"}, {"kq", "-3"}, {"w_d", "50"}},
       {"adams", "bdf", "erk", "dopri5"}},
      {{{"method", "didf_averaged"}, {"shifter", "derivative"}, {"w_d", "60"}, {"phi_d", "1"}}, {"adams", "bdf", "erk", "dopri5"}},
  };
  for (const Case& c : cases) {
    auto with = [&](const char* integrator) {
      auto s = c.sets;
      s.emplace_back("integrator", integrator);
      return simulate("didf_ex1", s);
    };
    const SimulationResult exact = with("exact");
    ASSERT_EQ(exact.status, RunStatus::kOk);
    EXPECT_EQ(exact.stats.rhs_evaluations, 0);
    for (const char* integrator : c.integrators) {
      const SimulationResult other = with(integrator);
      ASSERT_EQ(other.status, RunStatus::kOk) << integrator << ": " << other.message;
      const auto near = [&](double a, double b, const char* what) {
        EXPECT_NEAR(a, b, 5e-4 * std::abs(b) + 1e-9) << integrator << " " << what;
      };
      near(other.metrics.residual_amplitude, exact.metrics.residual_amplitude, "residual");
      near(other.metrics.ise, exact.metrics.ise, "ise");
      near(other.metrics.iae, exact.metrics.iae, "iae");
      near(other.metrics.effort_rms, exact.metrics.effort_rms, "effort_rms");
      near(other.metrics.peak_error, exact.metrics.peak_error, "peak_error");
    }
  }
}

// The nonlinear loops have no exact path: the reference is CVODE at rtol 1e-10 (a
// different method, multistep, four decades tighter). dopri5 at the default rtol 1e-6
// must reproduce the dithered DIDF residual within 2e-5 relative; for the adaptive
// methods, whose residual is ~1e-3 of the baseline, within 1e-5 of the baseline (the
// SUNDIALS integrators at rtol 1e-6 are off by the same order there).
TEST(DisturbanceSimulation, Dopri5MatchesATightReferenceOnTheNonlinearLoops) {
  struct Case {
    std::vector<std::pair<std::string, std::string>> sets;
    bool relative;
  };
  const std::vector<Case> cases = {
      {{{"method", "didf"}, {"w_d", "50"}}, true},
      {{{"method", "didf"}, {"w_d", "150"}}, true},
      {{{"method", "didf"}, {"design", "manual"}, {"kp", "-100"}, {"kq", "-3"}}, true},
      {{{"method", "adaptive_pll"}, {"w_d", "120"}}, false},
      {{{"method", "adaptive_indirect"}, {"w_d", "80"}}, false},
      {{{"method", "afc_known"}, {"profile", "drift"}, {"drift_rate", "20"}}, false},
  };
  for (const Case& c : cases) {
    auto with = [&](std::vector<std::pair<std::string, std::string>> extra) {
      auto s = c.sets;
      s.insert(s.end(), extra.begin(), extra.end());
      return simulate("didf_ex1", s);
    };
    const SimulationResult reference = with({{"integrator", "adams"}, {"rtol", "1e-10"}, {"atol", "1e-13"}});
    const SimulationResult fast = with({{"integrator", "dopri5"}});
    const SimulationResult automatic = with({});
    ASSERT_EQ(reference.status, RunStatus::kOk) << reference.message;
    ASSERT_EQ(fast.status, RunStatus::kOk) << fast.message;
    SCOPED_TRACE(c.sets.front().second + " " + c.sets.back().second);
    const DisturbanceMetrics& r = reference.metrics;
    const double tolerance = c.relative ? 2e-5 * r.residual_amplitude : 1e-5 * r.baseline_amplitude;
    EXPECT_NEAR(fast.metrics.residual_amplitude, r.residual_amplitude, tolerance);
    EXPECT_NEAR(fast.metrics.ise, r.ise, 1e-4 * r.ise);
    EXPECT_NEAR(fast.metrics.iae, r.iae, 1e-4 * r.iae);
    EXPECT_NEAR(fast.metrics.peak_error, r.peak_error, 1e-4 * r.peak_error);
    if (c.sets.front().second != "didf") {  // auto = dopri5 (the dithered didf takes its one-period map)
      EXPECT_EQ(automatic.metrics.residual_amplitude, fast.metrics.residual_amplitude);
    }
    EXPECT_GT(fast.stats.steps, 0);
    EXPECT_EQ(fast.stats.rhs_evaluations % 6, 2);  // FSAL: 6 per attempt, f(0), the start probe
  }
}

TEST(DisturbanceSimulation, ExactIntegralsMatchADenseQuadratureOfTheExactSolution) {
  // e(t) of the none loop from the matrix exponential at 200k points, trapezoid rule.
  const SimulationResult r = simulate("didf_ex1", {{"method", "none"}, {"integrator", "exact"}});
  Eigen::Matrix3d m;
  m << -200.0, 100.0, 0.0, 0.0, 0.0, -100.0, 0.0, 100.0, 0.0;
  const int n = 200000;
  const Eigen::Matrix3d step = (m * (1.0 / n)).exp();
  Eigen::Vector3d x(0.0, 1.0, 0.0);
  double ise = 0.0, iae = 0.0, previous = 0.0;
  for (int k = 1; k <= n; ++k) {
    x = step * x;
    const double e = -x(0);
    ise += 0.5 * (e * e + previous * previous) / n;
    iae += 0.5 * (std::abs(e) + std::abs(previous)) / n;
    previous = e;
  }
  EXPECT_NEAR(r.metrics.ise, ise, 1e-8);
  EXPECT_NEAR(r.metrics.iae, iae, 1e-4 * iae);
}

TEST(DisturbanceSimulation, StepLimitEndsTheRunAsASolverError) {
  for (const char* integrator : {"adams", "erk", "dopri5"}) {
    const SimulationResult r =
        simulate("didf_ex1", {{"method", "didf"}, {"integrator", integrator}, {"max_steps", "50"}});
    EXPECT_EQ(r.status, RunStatus::kSolverError) << integrator;
    EXPECT_NE(r.message.find(std::string(integrator) + " at t = "), std::string::npos) << r.message;
    EXPECT_TRUE(std::isnan(r.metrics.residual_amplitude));
  }
}

TEST(DisturbanceSimulation, UnstableCompensatedLoopIsReportedAsDiverged) {
  // Injection add with kp, kq = -2, -1 beyond the boundary (l = 1.2; a designed kp, kq
  // would be rescaled to keep N_d on it): |e| passes 1e6 (|A_d| + |r|) and the run stops
  // there with the time in the message; metrics that need a full run are NaN.
  for (const char* method : {"didf", "didf_averaged"}) {
    const SimulationResult r =
        simulate("didf_ex1", {{"method", method}, {"injection", "add"}, {"design", "manual"},
                              {"kp", "-2"}, {"kq", "-1"}, {"l", "1.2"}, {"horizon", "2"}});
    EXPECT_EQ(r.status, RunStatus::kDiverged) << method;
    EXPECT_NE(r.message.find("exceeds"), std::string::npos) << r.message;
    EXPECT_GT(r.metrics.peak_error, 1e6);
    EXPECT_TRUE(std::isnan(r.metrics.residual_amplitude));
  }
}

TEST(DisturbanceSimulation, ExactPathRefusesNonlinearLoops) {
  EXPECT_THROW(simulate("didf_ex1", {{"method", "adaptive_pll"}, {"integrator", "exact"}}), InputError);
  EXPECT_THROW(simulate("didf_ex1", {{"method", "didf"}, {"profile", "fm"}, {"dw", "5"}, {"integrator", "exact"}}),
               InputError);
  EXPECT_THROW(simulate("didf_ex1", {{"method", "none"}, {"profile", "drift"}, {"integrator", "exact"}}),
               InputError);
}

TEST(DisturbanceSimulation, WorkspaceIsReusedAcrossRuns) {
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  SolverWorkspace workspace;
  double first = 0.0;
  for (const char* method : {"didf_averaged", "none", "didf_averaged", "adaptive_pll", "didf_averaged"}) {
    const ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve({{"method", method}}, "didf_ex1"));
    const SimulationResult r = workspace.run(ClosedLoopModel(run.experiment), run.options);
    if (std::string(method) == "didf_averaged") {
      if (first == 0.0) first = r.metrics.residual_amplitude;
      EXPECT_EQ(r.metrics.residual_amplitude, first);  // bit-identical on reuse
    }
  }
}

TEST(DisturbanceSimulation, CancellationFlagInterrupts) {
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve({{"method", "didf"}}, "didf_ex1"));
  std::atomic<bool> cancel{true};
  run.options.cancel = &cancel;
  SolverWorkspace workspace;
  EXPECT_EQ(workspace.run(ClosedLoopModel(run.experiment), run.options).status, RunStatus::kInterrupted);
}

}  // namespace
}  // namespace ctrlsweep::disturbance
