#include "engine/disturbance/scenarios.hpp"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/disturbance/simulation.hpp"

namespace ctrlsweep::disturbance {
namespace {

std::string error_of(std::vector<std::pair<std::string, std::string>> sets,
                     const std::string& scenario = "didf_ex1") {
  try {
    const DisturbanceScenario& s = find_disturbance_scenario(scenario);
    build_scenario_run(s, s.schema.resolve(sets, s.name));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DisturbanceScenarios, BadParametersNameTheKeyAndValue) {
  EXPECT_NE(error_of({{"omega", "1"}}).find("unknown parameter 'omega' for scenario didf_ex1"), std::string::npos);
  EXPECT_EQ(error_of({{"w_d", "-5"}}), "w_d = -5: must be > 0 rad/s");
  EXPECT_EQ(error_of({{"l", "0"}}), "l = 0: must be > 0");
  EXPECT_EQ(error_of({{"A_d", "nan"}}), "A_d = 'nan': not finite");
  EXPECT_EQ(error_of({{"w0", "abc"}}), "w0 = 'abc': not a number");
  EXPECT_EQ(error_of({{"method", "lms"}}).substr(0, 21), "method = 'lms': expec");
  EXPECT_EQ(error_of({{"method", "didf"}, {"design", "manual"}, {"kp", "-2"}}), "design = manual needs both kp and kq");
  EXPECT_NE(error_of({{"kp", "-2"}}).find("only used with design = manual"), std::string::npos);
  EXPECT_NE(error_of({{"kc", "5"}}).find("unknown parameter 'kc'"), std::string::npos);  // ex1 has no kc
  EXPECT_EQ(error_of({{"max_steps", "1.5"}}), "max_steps = '1.5': must be a whole number");
  EXPECT_THROW(find_disturbance_scenario("didf_ex3"), InputError);
}

TEST(DisturbanceScenarios, ImproperControllerIsRejected) {
  EXPECT_THROW(FeedbackLoop(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}),
                            TransferFunction(Polynomial{0.0, 0.0, 1.0}, Polynomial{1.0, 1.0})),
               InputError);
  EXPECT_THROW(FeedbackLoop(TransferFunction(Polynomial{1.0, 1.0}, Polynomial{1.0, 1.0}),
                            TransferFunction(Polynomial{1.0}, Polynomial{1.0})),
               InputError);  // biproper plant: algebraic loop
}

TEST(DisturbanceScenarios, DefaultsAreTheSpecValues) {
  const DisturbanceScenario& ex2 = find_disturbance_scenario("didf_ex2");
  const ScenarioRun run = build_scenario_run(ex2, ex2.schema.resolve({}, ex2.name));
  EXPECT_DOUBLE_EQ(run.experiment.disturbance.amplitude, 2.0);
  EXPECT_NEAR(run.experiment.disturbance.w_d, 3.14159265358979, 1e-12);
  EXPECT_DOUBLE_EQ(run.options.horizon, 30.0);
  EXPECT_TRUE(run.experiment.loop.nominal_stable());  // kc = 5
}

// Every method's attenuation at the default tolerances within 0.01 dB of a tight
// reference (rtol 1e-10, atol 1e-13), at frequencies below, at and above each example's
// design frequency (docs/methods.md, "Accuracy of each method"). At rtol 1e-6 the
// indirect method was 0.021 dB off at w_d = 100 rad/s on didf_ex1; its default is 1e-7.
TEST(DisturbanceScenarios, EveryMethodIsWithinOneHundredthOfADecibelAtTheDefaults) {
  SolverWorkspace workspace;
  const auto attenuation = [&](const std::string& scenario, const std::string& method, const std::string& w_d,
                               bool tight) {
    const DisturbanceScenario& s = find_disturbance_scenario(scenario);
    std::vector<std::pair<std::string, std::string>> sets{{"method", method}, {"w_d", w_d}};
    // The reference integrated at tight tolerances (the default path of didf and the AFCs
    // is exact, which the reference must not share).
    if (tight) sets.insert(sets.end(), {{"rtol", "1e-10"}, {"atol", "1e-13"}, {"integrator", "dopri5"}});
    const ScenarioRun run = build_scenario_run(s, s.schema.resolve(sets, s.name));
    const SimulationResult result = workspace.run(ClosedLoopModel(run.experiment), run.options);
    EXPECT_EQ(result.status, RunStatus::kOk) << scenario << " " << method << " " << w_d;
    return result.metrics.attenuation_db;
  };
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases{
      {"didf_ex1", {"60", "100", "200"}}, {"didf_ex2", {"2", "3.14159", "6"}}};
  for (const auto& [scenario, frequencies] : cases) {
    for (const char* method : {"didf", "afc_known", "afc_fixed", "adaptive_indirect", "adaptive_pll"}) {
      for (const std::string& w_d : frequencies) {
        EXPECT_NEAR(attenuation(scenario, method, w_d, false), attenuation(scenario, method, w_d, true), 0.01)
            << scenario << " " << method << " at w_d = " << w_d;
      }
    }
  }
}

}  // namespace
}  // namespace ctrlsweep::disturbance
