#pragma once
// ProgressReporter: what a running sweep tells its user. On a terminal, a progress bar
// redrawn in place (done/total, rate, ETA, failures); otherwise (a log file, CI) one line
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

class ProgressReporter {
 public:
  ProgressReporter(std::ostream& out, std::string sweep, std::int64_t to_do, ProgressOptions options);
  void update(std::int64_t done, std::int64_t failed);
  void finish(std::int64_t done, std::int64_t failed);

  // "[#####-----]  50.0%  500/1000  1234 pt/s  ETA 0:00:01  3 failed" (for tests), with
  // the ETA from the overall rate, or `eta` seconds (NaN: unknown).
  static std::string bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed);
  static std::string bar_line(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed, double eta);

 private:
  void draw(std::int64_t done, std::int64_t failed, double elapsed);
  double eta(std::int64_t done, double elapsed) const;
  std::ostream& out_;
  std::string sweep_;
  std::int64_t to_do_;
  ProgressOptions options_;
  std::chrono::steady_clock::time_point started_, last_;
  bool drawn_ = false;
};

std::string format_duration(double seconds);  // "0:04:05", "2 d 3:04:05"

}  // namespace ctrlsweep
