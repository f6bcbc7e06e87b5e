#include "engine/transient/step_response.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "engine/transient/transient_analysis.hpp"

namespace ctrlsweep {
namespace {

TEST(StepResponse, SamplesAreTheExactSolution) {
  // G = 2/((s+1)(s+2)): y = 1 - 2 e^{-t} + e^{-2t}.
  const StepResponse r =
      simulate_step(TransferFunction(Polynomial{2.0}, Polynomial::from_highest_first({1, 3, 2})));
  const Eigen::VectorXd y = r.sampled(r.output_signal(0));
  for (int k = 0; k < r.samples(); k += 7) {
    const double t = r.time(k);
    EXPECT_NEAR(y(k), 1 - 2 * std::exp(-t) + std::exp(-2 * t), 2e-12) << "t = " << t;
  }
  // Between samples, at arbitrary instants, and the derivative signal.
  const LinearSignal dy = r.derivative(r.output_signal(0));
  for (double t : {0.0123, 0.5 * r.step(), 1.0 / 3.0, 2.718281828, 0.999 * r.horizon()}) {
    EXPECT_NEAR(r.value_at(r.output_signal(0), t), 1 - 2 * std::exp(-t) + std::exp(-2 * t), 2e-12);
    EXPECT_NEAR(r.value_at(dy, t), 2 * std::exp(-t) - 2 * std::exp(-2 * t), 1e-12);
  }
  EXPECT_NEAR(r.final_value(0), 1.0, 1e-14);
}

TEST(StepResponse, HorizonCoversTheSlowestPoleAndSettles) {
  // Slow pole at -0.05 next to a fast one at -50.
  const TransferFunction tf(Polynomial{2.5}, Polynomial::from_highest_first({1, 50.05, 2.5}));
  const StepResponse r = simulate_step(tf);
  EXPECT_GE(r.horizon(), 8.0 / 0.05 * 0.999);
  const Eigen::VectorXd y = r.sampled(r.output_signal(0));
  EXPECT_LT(std::abs(y(y.size() - 1) - 1.0), 0.005);
}

TEST(StepResponse, RepeatedPolesAreExtendedUntilSettled) {
  // (s+1)^10 settles far later than 8 / |Re p| = 8 s.
  std::vector<double> binomial{1, 10, 45, 120, 210, 252, 210, 120, 45, 10, 1};
  const StepResponse r = simulate_step(TransferFunction::all_pole(Polynomial::from_highest_first(binomial)));
  EXPECT_GT(r.horizon(), 17.5);
  const Eigen::VectorXd y = r.sampled(r.output_signal(0));
  EXPECT_LT(std::abs(y(y.size() - 1) - 1.0), 0.005);
}

TEST(StepResponse, FixedHorizonIsHonoured) {
  StepResponseOptions options;
  options.horizon = 3.0;
  const StepResponse r = simulate_step(TransferFunction(Polynomial{1.0}, Polynomial{1.0, 1.0}), options);
  EXPECT_NEAR(r.horizon(), 3.0, 1e-12);
}

TEST(StepResponse, RejectsUnstableAndStaticSystems) {
  EXPECT_THROW(simulate_step(TransferFunction(Polynomial{1.0}, Polynomial{-1.0, 1.0})), InputError);
  EXPECT_THROW(simulate_step(TransferFunction(Polynomial{1.0}, Polynomial{2.0})), InputError);
}

}  // namespace
}  // namespace ctrlsweep
