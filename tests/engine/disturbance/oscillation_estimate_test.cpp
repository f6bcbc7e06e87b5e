// The oscillation fit of `design didf --check-l` and its own reliability.
#include "engine/disturbance/oscillation_estimate.hpp"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace ctrlsweep::disturbance {
namespace {

std::vector<TraceSample> sampled(const std::function<double(double)>& e, double dt, double horizon) {
  std::vector<TraceSample> trace;
  for (double t = 0.0; t <= horizon; t += dt) trace.push_back(TraceSample{t, e(t), 0.0, 0.0, 0.0, 0.0, 0.0});
  return trace;
}

TEST(OscillationEstimate, OneDampedModeIsMeasuredAndReliable) {
  const auto trace = sampled([](double t) { return 1.0 + std::exp(-0.5 * t) * std::sin(7.0 * t); }, 1e-3, 6.0);
  const OscillationEstimate e = estimate_oscillation(trace, 0.5);
  EXPECT_NEAR(e.frequency, 7.0, 7e-3);
  EXPECT_NEAR(e.growth_rate, -0.5, 5e-3);
  EXPECT_TRUE(e.reliable) << e.why_unreliable;
  EXPECT_LT(e.frequency_spread, 0.02);
}

// Two modes of similar size beat: the half-cycles' lengths and the peaks vary, and the
// fitted frequency depends on where the record starts.
TEST(OscillationEstimate, TwoBeatingModesAreUnreliable) {
  const auto trace = sampled([](double t) { return std::sin(7.3 * t) + 0.9 * std::sin(6.5 * t + 0.3); }, 1e-3, 12.0);
  const OscillationEstimate e = estimate_oscillation(trace, 0.5);
  EXPECT_FALSE(e.reliable);
  EXPECT_NE(e.why_unreliable.find("more than one mode"), std::string::npos) << e.why_unreliable;
}

TEST(OscillationEstimate, AFewHalfCyclesAreUnreliable) {
  const auto trace = sampled([](double t) { return std::sin(3.0 * t); }, 1e-3, 4.0);  // 4 crossings after 0.2
  const OscillationEstimate e = estimate_oscillation(trace, 0.2);
  EXPECT_LT(e.half_cycles, 6);
  EXPECT_FALSE(e.reliable);
  EXPECT_NE(e.why_unreliable.find("half-cycles"), std::string::npos) << e.why_unreliable;
}

// A forcing at 6283 rad/s sampled 1.96 ms apart (32 samples per period of 100 rad/s)
// appears at |6283.19 - 2 x 3200| = 116.8 rad/s: a steady record there is flagged, one at
// another frequency is not.
TEST(OscillationEstimate, AnAliasedForcingIsNoMode) {
  const double dt = 2.0 * M_PI / 100.0 / 32.0, forcing = 2.0 * 10.0 * M_PI * 100.0;
  const double alias = std::abs(forcing - (2.0 * M_PI / dt) * std::round(forcing / (2.0 * M_PI / dt)));
  ASSERT_NEAR(alias, 116.8, 0.1);
  OscillationEstimate aliased = estimate_oscillation(sampled([&](double t) { return std::sin(forcing * t); }, dt, 1.0), 0.2);
  ASSERT_NEAR(aliased.frequency, alias, 0.01 * alias);
  flag_forcing_alias(aliased, forcing, dt);
  EXPECT_FALSE(aliased.reliable);
  EXPECT_NE(aliased.why_unreliable.find("periodic steady state"), std::string::npos) << aliased.why_unreliable;
  OscillationEstimate mode = estimate_oscillation(sampled([](double t) { return std::sin(97.8 * t); }, dt, 1.0), 0.2);
  flag_forcing_alias(mode, forcing, dt);
  EXPECT_TRUE(mode.reliable) << mode.why_unreliable;
}

}  // namespace
}  // namespace ctrlsweep::disturbance
