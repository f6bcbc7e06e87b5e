#include "engine/disturbance/disturbance_profile.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep::disturbance {
namespace {

DisturbanceSignal profile(FrequencyProfile kind) {
  DisturbanceSignal d;
  d.profile = kind;
  d.phase0 = 0.4;
  d.w_d = 100.0;
  d.w_d2 = 120.0;
  d.t_s = 0.3;
  d.drift_rate = 25.0;
  d.dw = 15.0;
  d.w_m = 7.0;
  return d;
}

class Profiles : public ::testing::TestWithParam<FrequencyProfile> {};

TEST_P(Profiles, PhaseIsTheIntegralOfTheFrequency) {
  const DisturbanceSignal d = profile(GetParam());
  EXPECT_DOUBLE_EQ(d.phase(0.0), 0.4);
  // Central differences of the analytic phase against the frequency (away from t_s).
  for (double t : {0.05, 0.21, 0.47, 0.8}) {
    const double h = 1e-6;
    EXPECT_NEAR((d.phase(t + h) - d.phase(t - h)) / (2 * h), d.frequency(t), 1e-5) << t;
  }
  // Trapezoid integral of the frequency against the phase difference, and the mean.
  double integral = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double a = 0.1 + 0.8 * k / n, b = 0.1 + 0.8 * (k + 1) / n;
    integral += 0.5 * (d.frequency(a) + d.frequency(b)) * (b - a);
  }
  // The trapezoid rule straddling the step's jump errs by up to one interval times the jump.
  const double tolerance = 1e-6 + (0.8 / n) * std::abs(d.w_d2 - d.w_d);
  EXPECT_NEAR(d.phase(0.9) - d.phase(0.1), integral, tolerance);
  EXPECT_NEAR(d.mean_frequency(0.1, 0.9), integral / 0.8, tolerance / 0.8);
}

INSTANTIATE_TEST_SUITE_P(All, Profiles,
                         ::testing::Values(FrequencyProfile::kConstant, FrequencyProfile::kStep,
                                           FrequencyProfile::kDrift, FrequencyProfile::kFm));

TEST(DisturbanceProfile, StepIsContinuousInPhase) {
  const DisturbanceSignal d = profile(FrequencyProfile::kStep);
  EXPECT_NEAR(d.phase(0.3 - 1e-12), d.phase(0.3 + 1e-12), 1e-9);
  EXPECT_EQ(d.frequency(0.29), 100.0);
  EXPECT_EQ(d.frequency(0.31), 120.0);
  EXPECT_THROW(parse_frequency_profile("chirp"), InputError);
}

TEST(DisturbanceProfile, OracleAfcTracksTimeVaryingFrequencies) {
  // The known-frequency AFC follows the true phase and P(j w_d(t)); the fixed one does not.
  const DisturbanceScenario& scenario = find_disturbance_scenario("didf_ex1");
  for (const auto& sets : std::vector<std::vector<std::pair<std::string, std::string>>>{
           {{"profile", "drift"}, {"drift_rate", "20"}},
           {{"profile", "fm"}, {"dw", "10"}, {"w_m", "5"}},
           {{"profile", "step"}, {"w_d2", "115"}, {"t_s", "0.4"}}}) {
    auto run_with = [&](const char* method) {
      auto s = sets;
      s.emplace_back("method", method);
      s.emplace_back("horizon", "2");
      const ScenarioRun run = build_scenario_run(scenario, scenario.schema.resolve(s, scenario.name));
      SolverWorkspace workspace;
      return workspace.run(ClosedLoopModel(run.experiment), run.options);
    };
    const SimulationResult known = run_with("afc_known");
    const SimulationResult fixed = run_with("afc_fixed");
    ASSERT_EQ(known.status, RunStatus::kOk) << known.message;
    EXPECT_LT(known.metrics.residual_amplitude, 0.05 * known.metrics.baseline_amplitude) << sets[0].second;
    EXPECT_GT(fixed.metrics.residual_amplitude, 2.0 * known.metrics.residual_amplitude) << sets[0].second;
  }
}

}  // namespace
}  // namespace ctrlsweep::disturbance
