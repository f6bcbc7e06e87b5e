#include "engine/transient/pole_metrics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

TEST(PoleMetrics, DampingAndMargin) {
  // -1 +- 1j has zeta = 1/sqrt(2); -9 and -10 are real (zeta = 1).
  const PoleMetrics m = pole_metrics({{-1, 1}, {-1, -1}, {-9, 0}, {-10, 0}});
  EXPECT_DOUBLE_EQ(m.max_real_part, -1.0);
  EXPECT_NEAR(m.min_damping_ratio, 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(m.max_natural_frequency, 10.0);
  EXPECT_TRUE(m.stable);
}

TEST(PoleMetrics, ImaginaryAxisPolesAreNotStable) {
  const PoleMetrics m = pole_metrics({{0, 2}, {0, -2}, {-1, 0}});
  EXPECT_FALSE(m.stable);
  EXPECT_DOUBLE_EQ(m.min_damping_ratio, 0.0);
  EXPECT_TRUE(std::isnan(pole_metrics({}).max_real_part));
}

}  // namespace
}  // namespace ctrlsweep
