// The `controller_design` scenario: a controller designed for a given plant. Checked
// against the transient scenario (a plant without zeros makes the reference response
// the target's own all-pole response), the Pendubot's state feedback, an independent
// simulation of the control signal, and its refusals.
#include <cmath>
#include <complex>
#include <random>
#include <string>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/catalog/scenario_catalog.hpp"
#include "engine/common/input_error.hpp"
#include "engine/numerics/polynomial.hpp"
#include "engine/pendubot/pendubot.hpp"
#include "engine/transient/transient_analysis.hpp"
#include "tests/engine/catalog/evaluate_point.hpp"
#include "tests/engine/transient/reference_step.hpp"

namespace ctrlsweep {
namespace {

using testing::evaluate_point;
using C = std::complex<double>;

const char* const kStepColumns[] = {"overshoot_pct", "undershoot_pct", "rise_time", "settling_time", "transient_time",
                                    "peak", "settling_min", "settling_max", "final_value", "bandwidth"};

TEST(ControllerDesignScenario, AllPolePlantsGiveTheTargetsOwnStepResponse) {
  // Plants without finite zeros, orders 1-6 (an integrator, real and complex poles).
  const std::vector<std::string> plants = {"3/(s+2)", "1/(s*(s+1))", "2/((s+1)*(s^2+s+4))",
                                           "1/(s*(s+1)*(s+2)*(s+5))", "10/((s+1)^2*(s^2+2*s+5)*(s+3))",
                                           "1/(s^2*(s+1)*(s+2)*(s^2+s+1))"};
  int compared = 0;
  for (std::size_t i = 0; i < plants.size(); ++i) {
    const int n = static_cast<int>(i) + 1;
    for (const std::string design : {"cra", "cdm", "dominant"}) {
      const int order = 2 * n - 1;
      if (order < 2) continue;
      const auto designed = evaluate_point("controller_design", {{"design", design}, {"plant", plants[i]}, {"tau", "1.5"}});
      ASSERT_EQ(designed.outcome.status, "ok") << plants[i] << " " << design << ": " << designed.outcome.message;
      EXPECT_LT(designed.real("coefficient_error"), 1e-10) << plants[i] << " " << design;
      EXPECT_EQ(std::get<long long>(designed.cell("order")), order);
      const auto target = evaluate_point("transient", {{"design", design}, {"order", std::to_string(order)}, {"tau", "1.5"}});
      for (const char* column : kStepColumns) {
        const double a = designed.real(column), b = target.real(column);
        EXPECT_NEAR(a, b, 1e-8 * std::max(1.0, std::abs(b))) << plants[i] << " " << design << ": " << column;
      }
      EXPECT_NEAR(designed.real("final_value"), 1.0, 1e-9);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 15);
}

TEST(ControllerDesignScenario, PeakControlEffortMatchesTheHoldPathsSamples) {
  const auto d = evaluate_point("controller_design", {{"design", "cra"}, {"plant", "(s+4)/(s*(s+1)*(s+2))"}, {"tau", "1"}});
  ASSERT_EQ(d.outcome.status, "ok") << d.outcome.message;
  // u / r = t0 A_p / P, simulated here by the zero-order-hold path on a dense grid.
  const double t0 = d.real("reference_gain");
  std::vector<double> p;
  for (std::size_t a = 0, b; a < d.text("polynomial").size(); a = b + 1) {
    b = d.text("polynomial").find(',', a);
    if (b == std::string::npos) b = d.text("polynomial").size();
    p.push_back(std::stod(d.text("polynomial").substr(a, b - a)));
  }
  const Polynomial characteristic = Polynomial::from_highest_first(p);  // 10 digits: tolerance below
  // u / r = t0 A_p / P by partial fractions, sampled densely (the test's own reference).
  const Polynomial effort = Polynomial::from_roots({C(0, 0), C(-1, 0), C(-2, 0)}) * (t0 / characteristic.leading_coefficient());
  const testing::ReferenceStep u(effort.highest_first(), characteristic.roots());
  double peak = 0.0;
  constexpr int kSamples = 1'000'000;
  for (int k = 0; k <= kSamples; ++k) peak = std::max(peak, std::abs(u(40.0 * k / kSamples)));
  EXPECT_NEAR(d.real("peak_control_effort"), peak, 1e-6 * peak);
}

TEST(ControllerDesignScenario, StateFeedbackOnThePendubotIsThePendubotsDesign) {
  // The top linearization written as a spec would write it.
  const std::string plant =
      "ss([0, 1, 0, 0; 51.9265, 0, -13.9704, 0; 0, 0, 0, 1; -52.8402, 0, 68.4210, 0], [0; 15.9549; 0; -29.3596], "
      "[1, 0, 0, 0], 0)";
  const auto d = evaluate_point("controller_design", {{"design", "dominant"}, {"feedback", "state"}, {"plant", plant}});
  ASSERT_EQ(d.outcome.status, "ok") << d.outcome.message;
  const PendubotResult reference = design_pendubot(PendubotLinearization::kTop, PendubotDesign::kDominant);
  std::string gains = d.text("controller");  // "[k1,k2,k3,k4]", 10 significant digits
  ASSERT_GE(gains.size(), 2u);
  gains = gains.substr(1, gains.size() - 2);
  std::vector<double> k;
  for (std::size_t a = 0, b; a <= gains.size(); a = b + 1) {
    b = std::min(gains.find(',', a), gains.size());
    k.push_back(std::stod(gains.substr(a, b - a)));
  }
  ASSERT_EQ(k.size(), 4u) << d.text("controller");
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(k[static_cast<std::size_t>(i)], reference.placement.gain(0, i), 1e-8 * std::abs(reference.placement.gain(0, i)));
  }
  EXPECT_NEAR(d.real("reference_gain"), reference.precompensator, 1e-9 * std::abs(reference.precompensator));
  EXPECT_NEAR(d.real("overshoot_pct"), reference.theta1.overshoot_pct, 1e-6);
  EXPECT_NEAR(d.real("settling_time"), reference.theta1.settling_time, 1e-6);
  EXPECT_NEAR(d.real("peak_control_effort"), reference.peak_u, 1e-6 * reference.peak_u);
}

TEST(ControllerDesignScenario, ThePendubotsLoopMetricsAreThoseOfItsLoopAtThePlantInput) {
  // |S(jw)| = |det(jwI - A) / det(jwI - A + BK)| (1 + L = P / A_p), scanned densely here.
  const PendubotResult r = design_pendubot(PendubotLinearization::kTop, PendubotDesign::kCra);
  const PendubotModel m = pendubot_model(PendubotLinearization::kTop);
  const auto p = evaluate_point("pendubot", {{"design", "cra"}, {"linearization", "top"}});
  ASSERT_EQ(p.outcome.status, "ok");
  const Eigen::MatrixXcd a = m.a.cast<C>(), closed = (m.a - m.b * r.placement.gain).cast<C>();
  double peak = 0.0;
  for (int i = 0; i <= 200000; ++i) {
    const C jw(0.0, std::pow(10.0, -3.0 + 6.0 * i / 200000.0));
    const Eigen::MatrixXcd identity = Eigen::MatrixXcd::Identity(4, 4);
    peak = std::max(peak, std::abs((jw * identity - a).determinant() / (jw * identity - closed).determinant()));
  }
  EXPECT_NEAR(p.real("sensitivity_peak"), peak, 1e-6 * peak);
  EXPECT_GE(p.real("sensitivity_peak"), peak * (1.0 - 1e-12));
  // The open-loop plant is unstable (the TOP equilibrium): a finite gain margin exists.
  EXPECT_TRUE(std::isfinite(p.real("phase_margin_deg")));
}

TEST(ControllerDesignScenario, IntegralActionAndAStrictlyProperController) {
  const auto i = evaluate_point("controller_design", {{"design", "cdm"}, {"plant", "1/((s+1)*(s+3))"}, {"integral", "yes"}});
  ASSERT_EQ(i.outcome.status, "ok") << i.outcome.message;
  EXPECT_EQ(std::get<long long>(i.cell("controller_order")), 2);
  EXPECT_EQ(std::get<long long>(i.cell("order")), 4);
  EXPECT_NE(i.text("controller").find(",0)"), std::string::npos) << i.text("controller");  // A_c(0) = 0
  const auto strict =
      evaluate_point("controller_design", {{"design", "cra"}, {"plant", "1/((s+1)*(s+3))"}, {"controller_order", "2"}});
  ASSERT_EQ(strict.outcome.status, "ok") << strict.outcome.message;
  EXPECT_EQ(std::get<long long>(strict.cell("order")), 4);
}

TEST(ControllerDesignScenario, RefusesWhatCannotBeDesigned) {
  const auto refused = [](const testing::Sets& sets, const std::string& words) {
    try {
      (void)evaluate_point("controller_design", sets);
      ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused({{"design", "cra"}, {"plant", "(s+1)/((s+1)*(s+2))"}}, "common factor");
  refused({{"design", "cra"}, {"plant", "1/(s+1)"}, {"controller_order", "3"}}, "strictly proper");
  refused({{"design", "cra"}, {"plant", "s^3/(s+1)"}}, "improper");
  refused({{"design", "poly"}, {"plant", "1/(s+1)^2"}, {"den", "1,2,1"}}, "order = 3 but P(s) has degree 2");
  refused({{"design", "cra"}, {"plant", "1/(s+1)"}, {"feedback", "state"}, {"integral", "yes"}}, "output-feedback");
}

// One workspace through a sequence of points, as a sweep thread evaluates them (its caches:
// the parsed plant, the plant's half of each design, the modal decomposition of the last
// denominator), gives every cell exactly as a fresh workspace per point: repeats, a plant
// parameter that changes, output and state feedback in turn, orders, a point that fails.
TEST(ControllerDesignScenario, AReusedWorkspaceGivesTheCellsOfAFreshOne) {
  const Scenario& scenario = find_scenario("controller_design");
  const ParameterSchema schema = scenario.schema().with_model_parameters({"kp"});
  const std::string chain = "ss([0, 1, 0; 0, 0, 1; 0, 0, 0], [0; 0; kp], [1, 0, 0], 0)";
  const std::string shorter = "ss([0, 1; 0, 0], [0; kp], [1, 0], 0)";
  const std::vector<std::vector<std::pair<std::string, std::string>>> points{
      {{"design", "cra"}, {"plant", "kp/(s*(s+1))"}, {"kp", "2"}},
      {{"design", "cra"}, {"plant", "kp/(s*(s+1))"}, {"kp", "2"}},
      {{"design", "cra"}, {"plant", "kp/(s*(s+1))"}, {"kp", "2"}, {"k", "1.5"}},
      {{"design", "cdm"}, {"plant", "kp/(s*(s+1))"}, {"kp", "3"}},
      {{"design", "cdm"}, {"plant", "kp/(s*(s+1))"}, {"kp", "3"}, {"integral", "yes"}},
      {{"design", "dominant"}, {"plant", chain}, {"kp", "3"}, {"feedback", "state"}},
      {{"design", "dominant"}, {"plant", chain}, {"kp", "3"}, {"feedback", "state"}, {"tau", "2"}},
      {{"design", "cra"}, {"plant", chain}, {"kp", "0.5"}, {"feedback", "state"}},
      {{"design", "cra"}, {"plant", shorter}, {"kp", "0.5"}, {"feedback", "state"}},  // fewer states
      {{"design", "cra"}, {"plant", chain}, {"kp", "0.5"}, {"feedback", "state"}},
      {{"design", "cra"}, {"plant", "(s+kp)/(s*(s+1)*(s+2))"}, {"kp", "0"}},  // a zero at s = 0: refused
      {{"design", "cra"}, {"plant", "(s+kp)/(s*(s+1)*(s+2))"}, {"kp", "-0"}},
      {{"design", "cra"}, {"plant", "(s+kp)/(s*(s+1)*(s+2))"}, {"kp", "4"}},
      {{"design", "cra"}, {"plant", "kp*(s+3)/((s+1)*(s+2)*(s+4))"}, {"kp", "0.5"}},
      {{"design", "cra"}, {"plant", "kp/(s*(s+1))"}, {"kp", "2"}},
  };
  const auto reused = scenario.make_workspace();
  for (std::size_t i = 0; i < points.size(); ++i) {
    SCOPED_TRACE("point " + std::to_string(i));
    const ParameterSet values = schema.resolve(points[i], "controller_design");
    // A refused point's message stands for its outcome.
    const auto outcome = [&](ScenarioWorkspace& workspace) {
      try {
        return scenario.evaluate(values, workspace, EvaluateOptions{});
      } catch (const InputError& e) {
        PointOutcome refused;
        refused.status = "refused";
        refused.message = e.what();
        return refused;
      }
    };
    const PointOutcome again = outcome(*reused);
    const auto fresh_workspace = scenario.make_workspace();
    const PointOutcome fresh = outcome(*fresh_workspace);
    EXPECT_EQ(again.status, fresh.status);
    EXPECT_EQ(again.message, fresh.message);
    ASSERT_EQ(again.cells.size(), fresh.cells.size());
    for (std::size_t c = 0; c < fresh.cells.size(); ++c) {
      EXPECT_TRUE(again.cells[c] == fresh.cells[c]) << scenario.result_columns()[c].name;
    }
  }
}

}  // namespace
}  // namespace ctrlsweep
