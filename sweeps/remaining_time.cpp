#include "sweeps/remaining_time.hpp"

#include <algorithm>
#include <cmath>

namespace ctrlsweep {
namespace {

// Weight of the sampled estimate, in points: a method's own measurements take over once
// a few of its points have finished.
constexpr double kPriorPoints = 4.0;

}  // namespace

RemainingTime::RemainingTime(std::vector<std::int64_t> to_do, std::vector<double> estimated_cost)
    : to_do_(std::move(to_do)),
      estimated_(std::move(estimated_cost)),
      done_(new std::atomic<std::int64_t>[to_do_.size()]),
      nanoseconds_(new std::atomic<std::int64_t>[to_do_.size()]) {
  estimated_.resize(to_do_.size(), 0.0);
  for (std::size_t m = 0; m < to_do_.size(); ++m) {
    done_[m] = 0;
    nanoseconds_[m] = 0;
  }
}

void RemainingTime::record(std::size_t method, double seconds) {
  if (method >= to_do_.size()) return;
  done_[method].fetch_add(1, std::memory_order_relaxed);
  nanoseconds_[method].fetch_add(static_cast<std::int64_t>(std::llround(std::max(seconds, 0.0) * 1e9)),
                                 std::memory_order_relaxed);
}

double RemainingTime::seconds_left(double elapsed) const {
  const std::size_t methods = to_do_.size();
  std::vector<double> done(methods), seconds(methods);
  double work = 0.0, all_done = 0.0;
  for (std::size_t m = 0; m < methods; ++m) {
    done[m] = static_cast<double>(done_[m].load(std::memory_order_relaxed));
    seconds[m] = 1e-9 * static_cast<double>(nanoseconds_[m].load(std::memory_order_relaxed));
    work += seconds[m];
    all_done += done[m];
  }
  if (all_done == 0.0 || elapsed <= 0.0 || work <= 0.0) return NAN;
  const double mean = work / all_done;  // for a method neither sampled nor started
  double left = 0.0;
  for (std::size_t m = 0; m < methods; ++m) {
    const double remaining = std::max(0.0, static_cast<double>(to_do_[m]) - done[m]);
    if (remaining == 0.0) continue;
    const double cost = estimated_[m] > 0.0 ? (seconds[m] + kPriorPoints * estimated_[m]) / (done[m] + kPriorPoints)
                        : done[m] > 0.0     ? seconds[m] / done[m]
                                            : mean;
    left += remaining * cost;
  }
  return left / (work / elapsed);
}

}  // namespace ctrlsweep
