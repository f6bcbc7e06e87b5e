#pragma once
// ProgressReporter: what a running sweep tells its user. On a terminal, a progress bar
// redrawn in place (done/total, the rate over the last 10 s, ETA, failures); otherwise (a log file, CI) one line
// every `log_interval` seconds. Call update() as often as convenient (it rate-limits
// itself) from one thread; finish() once at the end.

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace ctrlsweep {

class RemainingTime;

struct ProgressOptions {
  bool terminal = false;
  double redraw_interval = 0.2;
  double log_interval = 10.0;
  // The ETA by method costs (must outlive the reporter); null: points left over the
  // overall rate so far.
  const RemainingTime* remaining = nullptr;
};

// The rate a progress line shows: points per second over the last `window` seconds of
// the run (the samples it is given), so that a run that slows down (a loaded machine,
// costlier points) shows it; the mean since the start until one window has passed.
class RecentRate {
 public:
  explicit RecentRate(double window = 10.0) : window_(window) {}
  // The rate at `elapsed` seconds with `done` points done.
  double update(std::int64_t done, double elapsed);

 private:
  double window_;
  std::int64_t start_done_ = 0;
  double start_time_ = 0.0;
  double rate_ = -1.0;  // < 0: no window has passed yet
};

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, std::string sweep, std::int64_t to_do, ProgressOptions options);
  void update(std::int64_t done, std::int64_t failed);
  void finish(std::int64_t done, std::int64_t failed);

  // "[#####-----]  50.0%  500/1000  1234 pt/s  ETA 0:00:01  3 failed" (for tests), with
  // the ETA from the overall rate, or `eta` seconds (NaN: unknown), and the mean rate or
  // `rate` (the reporter shows RecentRate's).
  static std::string bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed);
  static std::string bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed, double eta,
                              double rate = -1.0);

 private:
  void draw(std::int64_t done, std::int64_t failed, double elapsed);
  double eta(std::int64_t done, double elapsed) const;
  std::ostream& out_;
  std::string sweep_;
  std::int64_t to_do_;
  ProgressOptions options_;
  std::chrono::steady_clock::time_point started_, last_;
  RecentRate rate_;
  bool drawn_ = false;
};

std::string format_duration(double seconds);  // "0:04:05", "2 d 3:04:05"

}  // namespace ctrlsweep
