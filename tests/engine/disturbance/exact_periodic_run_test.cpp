// The exact paths of the linear loops against the integrator at rtol 1e-12: the dithered
// DIDF by its one-period map (exact_periodic_run.cpp), the two AFCs at a constant frequency
// in their rotating frame (closed_loop_model.cpp, exact_linear_run.cpp).
#include <cmath>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/disturbance/scenarios.hpp"
#include "engine/disturbance/simulation.hpp"

namespace ctrlsweep::disturbance {
namespace {

using Sets = std::vector<std::pair<std::string, std::string>>;

SimulationResult simulate(const std::string& scenario_name, Sets sets, const char* integrator, bool trace = false) {
  const DisturbanceScenario& scenario = find_disturbance_scenario(scenario_name);
  sets.emplace_back("integrator", integrator);
  if (std::string(integrator) != "auto") {
    sets.emplace_back("rtol", "1e-12");
    sets.emplace_back("atol", "1e-14");
  }
  ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve(sets, scenario.name));
  run.options.keep_trace = trace;
  SolverWorkspace workspace;
  return workspace.run(ClosedLoopModel(run.experiment), run.options);
}

// Every stored metric of the two runs within `tolerance` relative (the window residual of
// a cancelling AFC, ~1e-3 of the baseline, relative to the baseline).
void expect_same_metrics(const SimulationResult& exact, const SimulationResult& reference, double tolerance,
                         const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(exact.status, reference.status) << exact.message << " / " << reference.message;
  EXPECT_EQ(exact.stats.rhs_evaluations, 0);
  if (exact.status != RunStatus::kOk) return;
  const DisturbanceMetrics &a = exact.metrics, &b = reference.metrics;
  const auto near = [&](double x, double y, double scale, const char* name) {
    if (std::isnan(y)) {
      EXPECT_TRUE(std::isnan(x)) << name;
      return;
    }
    EXPECT_NEAR(x, y, tolerance * scale) << name;
  };
  near(a.residual_amplitude, b.residual_amplitude, std::max(b.residual_amplitude, 1e-3 * b.baseline_amplitude),
       "residual_amplitude");
  near(a.baseline_amplitude, b.baseline_amplitude, b.baseline_amplitude, "baseline_amplitude");
  near(a.peak_error, b.peak_error, b.peak_error, "peak_error");
  near(a.ise, b.ise, b.ise, "ise");
  near(a.iae, b.iae, b.iae, "iae");
  near(a.effort_rms, b.effort_rms, b.effort_rms, "effort_rms");
  near(a.convergence_time, b.convergence_time, 1.0, "convergence_time");
  near(a.w_hat_final, b.w_hat_final, std::abs(b.w_hat_final), "w_hat_final");
  near(a.freq_error, b.freq_error, 1.0, "freq_error");
  EXPECT_EQ(a.window_start, b.window_start);
}

TEST(ExactPeriodicRun, AgreesWithTheIntegratorOnExampleOneAcrossTheDisturbanceFrequency) {
  for (const char* method : {"didf", "afc_known", "afc_fixed"}) {
    for (double w_d = 50.0; w_d <= 150.0; w_d += 12.5) {
      const Sets sets{{"method", method}, {"w_d", fmt::format("{}", w_d)}};
      const SimulationResult exact = simulate("didf_ex1", sets, "auto");
      expect_same_metrics(exact, simulate("didf_ex1", sets, "dopri5"), 1e-7, fmt::format("{} at w_d = {}", method, w_d));
      EXPECT_EQ(exact.stats.steps, std::string(method) == "didf" ? 1000 : exact.stats.steps);  // T = 1 ms over 1 s
    }
  }
}

TEST(ExactPeriodicRun, AgreesWithTheIntegratorOnExampleTwoAcrossTheDesignFrequencyAndGain) {
  for (const char* method : {"didf", "afc_known", "afc_fixed"}) {
    for (const char* w0 : {"4", "6", "7.31", "9"}) {
      for (const char* kc : {"1", "5", "20"}) {
        const Sets sets{{"method", method}, {"w0", w0}, {"kc", kc}};
        expect_same_metrics(simulate("didf_ex2", sets, "auto"), simulate("didf_ex2", sets, "dopri5"), 1e-7,
                            fmt::format("{} at w0 = {}, kc = {}", method, w0, kc));
      }
    }
  }
}

// Random stable user loops: plants of orders 1-3 with a PI or a lead controller, the DIDF
// designed from each loop, a dither ratio that makes the disturbance period
// incommensurate with the dither's, a reference step and a phase.
TEST(ExactPeriodicRun, AgreesWithTheIntegratorOnRandomUserLoops) {
  std::mt19937 generator(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int compared = 0, completed = 0;
  for (int trial = 0; compared < 20 && trial < 200; ++trial) {
    const int order = 1 + trial % 3;
    std::string den = "1";
    for (int i = 0; i < order; ++i) den += fmt::format("*(s+{:.4g})", 2.0 + 60.0 * unit(generator));
    const std::string plant = fmt::format("{:.4g}/({})", 20.0 + 400.0 * unit(generator), den);
    const std::string controller = trial % 2 == 0 ? fmt::format("{:.3g}*(s+{:.3g})/s", 0.2 + unit(generator), 1.0 + 5.0 * unit(generator))
                                                  : fmt::format("{:.3g}*(s+{:.3g})/(s+{:.3g})", 0.5 + unit(generator),
                                                                5.0 + 10.0 * unit(generator), 40.0 + 40.0 * unit(generator));
    // Enough dither periods in the horizon that auto takes the one-period map (40 per
    // state: at least 3 s x 20 x 40 / pi = 764 periods against at most 8 x 40).
    const double w_d = 40.0 + 60.0 * unit(generator);
    Sets sets{{"plant", plant}, {"controller", controller}, {"w_d", fmt::format("{:.6g}", w_d)},
              {"horizon", "3"}, {"rho", fmt::format("{:.6g}", 20.0 + 20.0 * unit(generator))},
              {"theta2", "0.4"}, {"phi_d", "0.7"}, {"r", "0.5"}};
    const SimulationResult none = simulate("loop", sets, "auto");
    if (none.status != RunStatus::kOk) continue;  // an unstable nominal loop: another draw
    for (const char* method : {"didf", "afc_known", "afc_fixed"}) {
      Sets with = sets;
      with.emplace_back("method", method);
      const SimulationResult exact = simulate("loop", with, "auto");
      expect_same_metrics(exact, simulate("loop", with, "dopri5"), 1e-7,
                          fmt::format("{} with plant {}, controller {}, w_d {}", method, plant, controller, w_d));
      completed += exact.status == RunStatus::kOk ? 1 : 0;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 20);
  EXPECT_GE(completed, 40);  // of 60 (44 with this seed): most loops stay stable under every method
}

// The trace of the one-period map is the integrator's at every sample (signals inside a
// period from the piece's series, not only at period ends).
TEST(ExactPeriodicRun, TraceMatchesTheIntegratorAtEverySample) {
  const Sets sets{{"method", "didf"}, {"w_d", "87"}, {"r", "0.3"}};
  const SimulationResult exact = simulate("didf_ex1", sets, "auto", true);
  const SimulationResult reference = simulate("didf_ex1", sets, "dopri5", true);
  ASSERT_EQ(exact.trace.size(), reference.trace.size());
  double scale = 0.0;
  for (const TraceSample& s : reference.trace) scale = std::max({scale, std::abs(s.e), std::abs(s.u), std::abs(s.c)});
  for (std::size_t i = 0; i < exact.trace.size(); ++i) {
    const TraceSample &a = exact.trace[i], &b = reference.trace[i];
    ASSERT_EQ(a.t, b.t);
    EXPECT_NEAR(a.e, b.e, 1e-9 * scale) << "t = " << a.t;
    EXPECT_NEAR(a.y, b.y, 1e-9 * scale) << "t = " << a.t;
    EXPECT_NEAR(a.u, b.u, 1e-9 * scale) << "t = " << a.t;
    EXPECT_NEAR(a.c, b.c, 1e-9 * scale) << "t = " << a.t;
    EXPECT_NEAR(a.d, b.d, 1e-12) << "t = " << a.t;
  }
}

// Diverging loops stop at the same sample on both paths.
TEST(ExactPeriodicRun, UnstableDitheredLoopDivergesAsOnTheIntegrator) {
  const Sets sets{{"method", "didf"}, {"injection", "add"}, {"design", "manual"}, {"kp", "-2"}, {"kq", "-1"},
                  {"l", "1.2"}, {"horizon", "2"}};
  const SimulationResult exact = simulate("didf_ex1", sets, "auto");
  const SimulationResult reference = simulate("didf_ex1", sets, "dopri5");
  EXPECT_EQ(exact.status, RunStatus::kDiverged);
  EXPECT_EQ(reference.status, RunStatus::kDiverged);
  EXPECT_EQ(exact.message.substr(exact.message.find("at t =")), reference.message.substr(reference.message.find("at t =")));
}

// Where the map would not pay (few dither periods in the horizon against the loop's
// states) or would not fit (a slow dither against a fast loop: pieces of the period without
// bound), auto integrates and exact refuses with the reason; the piece count never
// overflows (rho = 1e-12 made it wrap to one piece, and the run diverge).
TEST(ExactPeriodicRun, SlowDitherOrFewPeriodsTakeTheIntegrator) {
  for (const char* rho : {"1e-12", "1e-9", "0.001", "1"}) {
    const Sets sets{{"method", "didf"}, {"rho", rho}, {"design", "manual"}, {"kp", "-100"}, {"kq", "-3"}};
    const SimulationResult automatic = simulate("didf_ex1", sets, "auto");
    ASSERT_EQ(automatic.status, RunStatus::kOk) << rho << ": " << automatic.message;
    EXPECT_GT(automatic.stats.rhs_evaluations, 0) << rho;
    try {
      simulate("didf_ex1", sets, "exact");
      ADD_FAILURE() << "exact accepted rho = " << rho;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("one-period map"), std::string::npos) << e.what();
    }
  }
  // No dither at all, in effect: the baseline, as the integrator says.
  const SimulationResult none = simulate("didf_ex1", {{"method", "didf"}, {"rho", "1e-12"}}, "auto");
  ASSERT_EQ(none.status, RunStatus::kOk);
  EXPECT_NEAR(none.metrics.residual_amplitude, none.metrics.baseline_amplitude, 1e-6);
  // Enough periods: the map.
  EXPECT_EQ(simulate("didf_ex1", {{"method", "didf"}, {"rho", "10"}, {"design", "manual"}, {"kp", "-100"},
                                  {"kq", "-3"}}, "auto")
                .stats.rhs_evaluations,
            0);
}

// The other profiles and the nonlinear methods keep the integrator.
TEST(ExactPeriodicRun, NonConstantProfilesAndAdaptiveMethodsKeepTheIntegrator) {
  for (const Sets& sets : {Sets{{"method", "didf"}, {"profile", "drift"}, {"drift_rate", "20"}},
                           Sets{{"method", "afc_fixed"}, {"profile", "step"}, {"w_d2", "110"}},
                           Sets{{"method", "adaptive_pll"}}, Sets{{"method", "adaptive_indirect"}}}) {
    const SimulationResult automatic = simulate("didf_ex1", sets, "auto");
    EXPECT_GT(automatic.stats.rhs_evaluations, 0) << sets.front().second;
  }
}

}  // namespace
}  // namespace ctrlsweep::disturbance
