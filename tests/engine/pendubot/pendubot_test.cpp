#include "engine/pendubot/pendubot.hpp"

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/models/state_space.hpp"
#include "engine/transient/step_response.hpp"

namespace ctrlsweep {
namespace {

// Two decimals: the paper truncates some entries (-10.2083 is printed -10.20) and rounds
// others (-1.9474 is printed -1.95), so the match is |K - K_paper| < 0.01.
void expect_gain(const PendubotResult& r, std::array<double, 4> expected) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.placement.gain(i), expected[i], 0.01) << "K(" << i << ")";
}

TEST(Pendubot, ReferenceGainsOfTableOne) {
  expect_gain(design_pendubot(PendubotLinearization::kTop, PendubotDesign::kDominant),
              {-10.20, -2.27, -14.07, -1.95});
  expect_gain(design_pendubot(PendubotLinearization::kMid, PendubotDesign::kDominant),
              {9.68, 1.63, 14.07, 1.94});
  expect_gain(design_pendubot(PendubotLinearization::kTop, PendubotDesign::kCdm),
              {-4.06, -1.15, -8.01, -0.96});
}

TEST(Pendubot, EveryDesignPlacesItsTargetRoots) {
  for (auto lin : kPendubotLinearizations) {
    for (auto design : kPendubotDesigns) {
      const PendubotResult r = design_pendubot(lin, design);
      EXPECT_LT(r.placement.max_relative_pole_error, 1e-6) << to_string(lin) << "/" << to_string(design);
      EXPECT_NEAR(r.theta1.final_value, 1.0, 1e-9);  // the precompensator gives unit DC gain
      EXPECT_GT(r.peak_u, 0.0);
      EXPECT_GT(r.control_energy, 0.0);
    }
  }
}

TEST(Pendubot, TargetsAreTheSpecPolynomials) {
  EXPECT_EQ(pendubot_target(PendubotDesign::kDominant).highest_first(),
            (std::vector<double>{1, 21, 130, 218, 180}));
  const std::vector<double> cdm = pendubot_target(PendubotDesign::kCdm).highest_first();
  const std::vector<double> expected{1, 10, 50, 125, 125};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(cdm[i], expected[i], 1e-10);
  // CRA target: the monic form of 0.0063 s^4 + 0.0797 s^3 + 0.4082 s^2 + s + 1.
  const std::vector<double> cra = pendubot_target(PendubotDesign::kCra).highest_first();
  EXPECT_NEAR(cra[4] / cra[3], 1.0, 1e-12);
  EXPECT_NEAR(1.0 / cra[4], 0.0063, 5e-5);
}

TEST(Pendubot, ControlEnergyMatchesQuadrature) {
  // integral (u - u_final)^2 dt by the trapezoid rule on a long exact simulation.
  const PendubotResult r = design_pendubot(PendubotLinearization::kTop, PendubotDesign::kCdm);
  const PendubotModel model = pendubot_model(PendubotLinearization::kTop);
  const Eigen::MatrixXd acl = model.a - model.b * r.placement.gain;
  Eigen::MatrixXd c = -r.placement.gain;
  Eigen::MatrixXd d = Eigen::MatrixXd::Constant(1, 1, r.precompensator);
  StepResponseOptions options;
  options.horizon = 30.0;
  options.min_samples = 300000;
  options.max_initial_samples = 300000;
  const StepResponse response =
      StepResponse::simulate(StateSpace(acl, model.b * r.precompensator, c, d), options);
  const Eigen::VectorXd u = response.sampled(response.output_signal(0));
  double energy = 0.0;
  for (int k = 0; k + 1 < u.size(); ++k) {
    const double e0 = u(k) - r.u_final, e1 = u(k + 1) - r.u_final;
    energy += 0.5 * (e0 * e0 + e1 * e1) * response.step();
  }
  EXPECT_NEAR(energy, r.control_energy, 1e-6 * r.control_energy);
}

TEST(Pendubot, ParsesNames) {
  EXPECT_EQ(parse_pendubot_design("proposed"), PendubotDesign::kProposed);
  EXPECT_EQ(parse_pendubot_linearization("mid"), PendubotLinearization::kMid);
  EXPECT_THROW(parse_pendubot_design("lqr"), InputError);
}

}  // namespace
}  // namespace ctrlsweep
