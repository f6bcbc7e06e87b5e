// What a running sweep prints: the terminal bar and the periodic log line.
#include "sweeps/progress_reporter.hpp"

#include <sstream>

#include <gtest/gtest.h>

namespace ctrlsweep {
namespace {

TEST(ProgressReporter, BarShowsFractionRateAndEta) {
  EXPECT_EQ(ProgressReporter::bar_line(500, 1000, 3, 2.0),
            "[###############---------------]  50.0%  500/1000  250 pt/s  ETA 0:00:02  3 failed");
  EXPECT_EQ(ProgressReporter::bar_line(0, 10, 0, 0.0), "[------------------------------]   0.0%  0/10  0 pt/s  ETA ?");
}

// The rate shown is the last window's, not the mean since the start: a run that slows
// from 100 to 10 points/s shows 10 once a window has passed at the slower rate.
TEST(ProgressReporter, TheRateIsTheLastWindowsNotTheMean) {
  RecentRate rate(10.0);
  EXPECT_EQ(rate.update(0, 0.0), 0.0);
  EXPECT_EQ(rate.update(100, 1.0), 100.0);    // within the first window: the mean
  EXPECT_EQ(rate.update(1000, 10.0), 100.0);  // the first window closes
  EXPECT_EQ(rate.update(1050, 15.0), 100.0);  // the last closed window's rate until the next closes
  EXPECT_EQ(rate.update(1100, 20.0), 10.0);   // the mean would be 55
}

TEST(ProgressReporter, DurationsReadLikeClocks) {
  EXPECT_EQ(format_duration(0.4), "0:00:00");
  EXPECT_EQ(format_duration(245), "0:04:05");
  EXPECT_EQ(format_duration(2 * 86400 + 3 * 3600 + 4 * 60 + 5), "2 d 3:04:05");
  EXPECT_EQ(format_duration(-1), "?");
}

TEST(ProgressReporter, LogLinesAreRateLimitedAndTerminalsGetANewlineAtTheEnd) {
  std::ostringstream log;
  ProgressReporter quiet(log, "s", 10, ProgressOptions{.terminal = false, .log_interval = 3600});
  quiet.update(5, 0);
  quiet.finish(10, 0);
  EXPECT_EQ(log.str(), "");  // nothing within the interval; the run summary follows elsewhere
  std::ostringstream tty;
  ProgressReporter bar(tty, "s", 10, ProgressOptions{.terminal = true, .redraw_interval = 0});
  bar.update(5, 1);
  bar.finish(10, 1);
  EXPECT_NE(tty.str().find("\rs ["), std::string::npos);
  EXPECT_NE(tty.str().find("10/10"), std::string::npos);
  EXPECT_EQ(tty.str().back(), '\n');
}

}  // namespace
}  // namespace ctrlsweep
