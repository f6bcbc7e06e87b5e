#pragma once
// RemainingTime: the ETA of a run whose methods differ in cost. Points are handed out in
// index order, methods outermost, so a run spends its first minutes on one method: the
// plain "points left / points per second so far" is off by the cost ratio of the
// methods (an ETA of 40 s for a run that ended after 14 s). Here each method's points
// left are weighted by that method's cost per point (measured on its finished points,
// started from a sampled estimate, see cost_estimate.hpp), and the work so far measures
// how many seconds of point evaluation the run completes per second of wall time (its
// parallelism and overheads included).
//
// record() may be called from any number of threads; seconds_left() from any one.
// Not copyable.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace ctrlsweep {

class RemainingTime {
 public:
  // to_do[m]: points of method m that the run computes; estimated_cost[m]: seconds per
  // point on one thread from a sample (empty or 0: not sampled).
  RemainingTime(std::vector<std::int64_t> to_do, std::vector<double> estimated_cost);
  RemainingTime(const RemainingTime&) = delete;
  RemainingTime& operator=(const RemainingTime&) = delete;

  // A point of method m was evaluated in `seconds`.
  void record(std::size_t method, double seconds);
  // Wall seconds left after `elapsed` seconds of the run; NaN before any point finished.
  double seconds_left(double elapsed) const;

 private:
  std::vector<std::int64_t> to_do_;
  std::vector<double> estimated_;
  std::unique_ptr<std::atomic<std::int64_t>[]> done_, nanoseconds_;
};

}  // namespace ctrlsweep
