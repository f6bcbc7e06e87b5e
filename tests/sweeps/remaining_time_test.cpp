// The ETA by method costs against hand-computed values: the plain rate-based ETA is off
// by the methods' cost ratio, this one is not.
#include "sweeps/remaining_time.hpp"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "sweeps/progress_reporter.hpp"

namespace ctrlsweep {
namespace {

TEST(RemainingTime, UnknownBeforeAnyPointFinished) {
  const RemainingTime eta({10, 10}, {1.0, 0.01});
  EXPECT_TRUE(std::isnan(eta.seconds_left(3.0)));
}

TEST(RemainingTime, WeighsThePointsLeftByTheirMethodsCost) {
  // Half of an expensive method done (1 s per point, one thread busy for 5 s); a cheap
  // method (0.01 s per point) not started.
  RemainingTime eta({10, 10}, {1.0, 0.01});
  for (int i = 0; i < 5; ++i) eta.record(0, 1.0);
  EXPECT_NEAR(eta.seconds_left(5.0), 5 * 1.0 + 10 * 0.01, 1e-9);
  // The plain ETA says 15 s: 15 points left at 1 point/s.
  EXPECT_NE(ProgressReporter::bar_line(5, 20, 0, 5.0).find("ETA 0:00:15"), std::string::npos);
  // Without a sample, an unstarted method is taken at the mean cost so far.
  RemainingTime unsampled({10, 10}, {});
  for (int i = 0; i < 5; ++i) unsampled.record(0, 1.0);
  EXPECT_NEAR(unsampled.seconds_left(5.0), 15.0, 1e-9);
}

TEST(RemainingTime, MeasuredCostsTakeOverFromTheSampleAndParallelismCounts) {
  // Sampled at 1 s per point, measured at 3 s: the measurement dominates as points
  // finish, (sum + 4 x sample) / (n + 4).
  RemainingTime eta({20}, {1.0});
  for (int i = 0; i < 12; ++i) eta.record(0, 3.0);
  // 36 s of evaluation in 18 s of wall time: two threads' worth.
  const double cost = (36.0 + 4 * 1.0) / (12 + 4);
  EXPECT_NEAR(eta.seconds_left(18.0), 8 * cost / 2.0, 1e-9);
}

TEST(RemainingTime, FinishedMethodsAndUnknownMethodsAreIgnored) {
  RemainingTime eta({2, 4}, {0.5, 0.5});
  eta.record(0, 0.5);
  eta.record(0, 0.5);
  eta.record(7, 100.0);  // no such method
  EXPECT_NEAR(eta.seconds_left(1.0), 4 * 0.5, 1e-9);
}

TEST(RemainingTime, TheProgressLineUsesIt) {
  // No point recorded: the reporter's ETA is unknown although its own count says 5 done
  // (where the plain rate would give a number).
  const RemainingTime eta({10, 10}, {1.0, 0.01});
  std::ostringstream tty;
  ProgressReporter bar(tty, "s", 20, ProgressOptions{.terminal = true, .redraw_interval = 0, .remaining = &eta});
  bar.finish(5, 0);
  EXPECT_NE(tty.str().find("ETA ?"), std::string::npos) << tty.str();
  std::ostringstream plain;
  ProgressReporter plain_bar(plain, "s", 20, ProgressOptions{.terminal = true, .redraw_interval = 0});
  plain_bar.finish(5, 0);
  EXPECT_EQ(plain.str().find("ETA ?"), std::string::npos) << plain.str();
}

}  // namespace
}  // namespace ctrlsweep
