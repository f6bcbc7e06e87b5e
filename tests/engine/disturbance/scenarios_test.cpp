#include "engine/disturbance/scenarios.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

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

}  // namespace
}  // namespace ctrlsweep::disturbance
