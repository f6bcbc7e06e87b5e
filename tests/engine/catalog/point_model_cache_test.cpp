// PointModelCache: a hit returns exactly what a fresh evaluation gives; a new text or a
// new value of a model parameter evaluates again; the name checks run at every call.
#include "engine/catalog/point_model_cache.hpp"

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/common/input_error.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep {
namespace {

// A ParameterSet refers to its schema: the schemas live as long as the test.
ParameterSet values_of(const std::vector<std::pair<std::string, std::string>>& sets,
                       const std::vector<std::string>& model_parameters) {
  static std::vector<std::unique_ptr<ParameterSchema>> schemas;
  const Scenario& scenario = find_scenario("controller_design");
  schemas.push_back(std::make_unique<ParameterSchema>(scenario.schema().with_model_parameters(model_parameters)));
  return schemas.back()->resolve(sets, "controller_design");
}

void expect_same(const TransferFunction& a, const TransferFunction& b) {
  EXPECT_EQ(a.numerator().coefficients(), b.numerator().coefficients());
  EXPECT_EQ(a.denominator().coefficients(), b.denominator().coefficients());
}

TEST(PointModelCache, HitsEqualFreshEvaluationsAndChangesEvaluateAgain) {
  const std::string text = "kp/(s*(tm*s+1))";
  PointModelCache cache;
  for (const auto& [kp, tm] : std::vector<std::pair<std::string, std::string>>{
           {"2", "0.5"}, {"2", "0.5"}, {"3", "0.5"}, {"3", "0.25"}, {"2", "0.5"}}) {
    const ParameterSet v = values_of({{"plant", text}, {"kp", kp}, {"tm", tm}}, {"kp", "tm"});
    expect_same(cache.transfer_function(text, "plant", v), disturbance::point_transfer_function(text, "plant", v));
    const StateSpace& ss = cache.state_space(text, "plant", v);
    const StateSpace fresh = disturbance::point_model(text, "plant", v).state_space([&](std::string_view n) {
      return v.number(n);
    });
    EXPECT_EQ(ss.a(), fresh.a());
    EXPECT_EQ(ss.c(), fresh.c());
  }
  // Another text in the same cache.
  const ParameterSet v = values_of({{"plant", "1/(s+kp)"}, {"kp", "4"}}, {"kp"});
  expect_same(cache.transfer_function("1/(s+kp)", "plant", v), TransferFunction(Polynomial{1.0}, Polynomial{4.0, 1.0}));
}

TEST(PointModelCache, NameChecksRunAtEveryCall) {
  PointModelCache cache;
  const ParameterSet with = values_of({{"plant", "kp/(s+1)"}, {"kp", "2"}}, {"kp"});
  (void)cache.transfer_function("kp/(s+1)", "plant", with);
  // The same text against a schema without kp: the cached parse must not hide the error.
  const ParameterSet without = values_of({{"plant", "kp/(s+1)"}}, {});
  try {
    (void)cache.transfer_function("kp/(s+1)", "plant", without);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown name 'kp'"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)cache.transfer_function("1/(s+", "plant", without), InputError);
}

}  // namespace
}  // namespace ctrlsweep
