#pragma once
// estimate_cost(): what a sweep's points cost, measured rather than guessed. A few
// points of each method, spread evenly over that method's part of the grid, are
// evaluated on the calling thread; their mean evaluation time is the method's cost per
// point. Methods differ by orders of magnitude (an exact LTI evaluation against an
// adaptive loop integrated in time), so an estimate, and an ETA, needs one cost per
// method. Where the spec keeps traces, one traced point per method gives the trace rows
// a traced point stores. With `measure_storage`, the sampled points (and that trace) are
// written through a ResultWriter into a scratch results file in the temporary
// directory, removed afterwards, which gives the writer's CPU time per stored row.
// `run --check` prints the estimate.
//
// Wall time (wall_seconds()): the computation spread over the threads that run at once
// (at most the machine's cores), storage on its own thread sharing those cores.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

struct CostEstimateOptions {
  double seconds_per_method = 0.3;  // sampling budget per method (the first sample always runs)
  int max_samples_per_method = 64;
  bool measure_storage = true;
  const std::atomic<bool>* cancel = nullptr;  // a stop ends the sampling early
};

struct MethodCost {
  std::string method;
  std::int64_t points = 0;          // of this method in the grid
  std::int64_t traced_points = 0;   // of those, kept with traces
  int samples = 0;
  double seconds_per_point = 0.0;   // mean evaluation time of one point on one thread
  double trace_rows_per_traced_point = 0.0;
};

struct CostEstimate {
  std::vector<MethodCost> methods;  // in the spec's order
  int samples = 0;
  double sampling_seconds = 0.0;    // what the sampling took (storage measurement included)
  // Writer CPU per stored row (point or trace sample); 0 if not measured (or the
  // temporary directory was unusable).
  double storage_seconds_per_row = 0.0;

  // Of `points[m]` points of each method m still to compute (the grid's when empty):
  double cpu_seconds(const std::vector<std::int64_t>& points = {}) const;      // evaluation, one thread
  double storage_seconds(const std::vector<std::int64_t>& points = {}) const;  // the writer's CPU
  double wall_seconds(int threads, const std::vector<std::int64_t>& points = {}) const;
};

CostEstimate estimate_cost(const SweepSpec& spec, const PointGrid& grid, const CostEstimateOptions& options = {});

// Threads that run at the same time: `threads`, at most the machine's cores.
int parallel_threads(int threads);

}  // namespace ctrlsweep
