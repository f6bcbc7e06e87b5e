#include "engine/disturbance/dormand_prince.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

namespace ctrlsweep::disturbance {
namespace {

// x'' = -w^2 x with a forcing: x' = v, v' = -w^2 x + cos(t). Exact solution for
// x(0) = v(0) = 0 and w != 1: x = (cos t - cos w t) / (w^2 - 1).
struct Forced {
  double w;
  static void call(const void* context, double t, const double* x, double* dx) {
    const double w = static_cast<const Forced*>(context)->w;
    dx[0] = x[1];
    dx[1] = -w * w * x[0] + std::cos(t);
  }
  double exact(double t) const { return (std::cos(t) - std::cos(w * t)) / (w * w - 1.0); }
};

DormandPrinceOptions options(double rtol, double end) {
  DormandPrinceOptions o;
  o.rtol = rtol;
  o.atol = {1e-12, 1e-12};
  o.end_time = end;
  return o;
}

TEST(DormandPrince54, DenseOutputFollowsTheExactSolution) {
  const Forced system{3.0};
  DormandPrince54 dp;
  dp.reset({&Forced::call, &system}, 0.0, {0.0, 0.0}, options(1e-9, 10.0));
  double x[2];
  double worst = 0.0;
  for (int k = 0; k <= 1000; ++k) {  // many points per step: the interpolant, not the steps
    const double t = 10.0 * k / 1000;
    ASSERT_EQ(dp.evaluate(t, x), DormandPrince54::Status::kOk);
    worst = std::max(worst, std::abs(x[0] - system.exact(t)));
  }
  EXPECT_LT(worst, 1e-7);
  EXPECT_EQ(dp.time(), 10.0);  // landed on the end time, not past it
  // FSAL: six per attempted step, plus f(t0) and the starting-step probe.
  EXPECT_EQ(dp.rhs_evaluations() % 6, 2);
  EXPECT_GE(dp.rhs_evaluations(), 6 * dp.steps() + 2);
}

TEST(DormandPrince54, ErrorFollowsTheTolerance) {
  // Tighter rtol -> proportionally smaller global error (within a decade per two decades
  // of rtol), and more steps: the controller is doing its job.
  const Forced system{2.0};
  double previous_error = 1.0;
  long previous_steps = 0;
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    DormandPrince54 dp;
    dp.reset({&Forced::call, &system}, 0.0, {0.0, 0.0}, options(rtol, 20.0));
    double x[2];
    ASSERT_EQ(dp.evaluate(20.0, x), DormandPrince54::Status::kOk);
    const double error = std::abs(x[0] - system.exact(20.0));
    EXPECT_LT(error, 1e3 * rtol) << rtol;
    EXPECT_LT(error, previous_error) << rtol;
    EXPECT_GT(dp.steps(), previous_steps) << rtol;
    previous_error = error;
    previous_steps = dp.steps();
  }
}

TEST(DormandPrince54, UncontrolledComponentsDoNotDriveTheStep) {
  // A third state integrating x^2 with atol = inf: same steps as without it.
  struct WithIntegral {
    static void call(const void* context, double t, const double* x, double* dx) {
      Forced::call(context, t, x, dx);
      dx[2] = x[0] * x[0];
    }
  };
  const Forced system{3.0};
  DormandPrince54 plain, with;
  plain.reset({&Forced::call, &system}, 0.0, {0.0, 0.0}, options(1e-8, 5.0));
  DormandPrinceOptions o = options(1e-8, 5.0);
  o.atol.push_back(std::numeric_limits<double>::infinity());
  with.reset({&WithIntegral::call, &system}, 0.0, {0.0, 0.0, 0.0}, o);
  double a[2], b[3];
  ASSERT_EQ(plain.evaluate(5.0, a), DormandPrince54::Status::kOk);
  ASSERT_EQ(with.evaluate(5.0, b), DormandPrince54::Status::kOk);
  EXPECT_EQ(plain.steps(), with.steps());
  EXPECT_EQ(a[0], b[0]);
  // int_0^5 x^2 dt against a fine trapezoid of the exact solution.
  double integral = 0.0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double t0 = 5.0 * k / n, t1 = 5.0 * (k + 1) / n;
    integral += 0.5 * (std::pow(system.exact(t0), 2) + std::pow(system.exact(t1), 2)) * (t1 - t0);
  }
  EXPECT_NEAR(b[2], integral, 1e-7 * integral);
}

TEST(DormandPrince54, StepLimitAndBlowUpAreReported) {
  const Forced system{3.0};
  DormandPrince54 dp;
  DormandPrinceOptions o = options(1e-10, 100.0);
  o.max_steps = 10;
  dp.reset({&Forced::call, &system}, 0.0, {0.0, 0.0}, o);
  double x[2];
  EXPECT_EQ(dp.evaluate(100.0, x), DormandPrince54::Status::kStepLimit);
  struct Blowup {  // x' = x^2 from x(0) = 1: x = 1/(1 - t), infinite at t = 1
    static void call(const void*, double, const double* x, double* dx) { dx[0] = x[0] * x[0]; }
  };
  DormandPrince54 blow;
  DormandPrinceOptions b;
  b.rtol = 1e-8;
  b.atol = {1e-12};
  b.end_time = 2.0;
  blow.reset({&Blowup::call, nullptr}, 0.0, {1.0}, b);
  double y[1];
  EXPECT_NE(blow.evaluate(2.0, y), DormandPrince54::Status::kOk);
  EXPECT_NEAR(blow.time(), 1.0, 1e-3);  // stopped at the singularity, not beyond
}

}  // namespace
}  // namespace ctrlsweep::disturbance
