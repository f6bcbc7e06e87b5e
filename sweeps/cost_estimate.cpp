#include "sweeps/cost_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

#include "storage/result_writer.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "sweeps/point_evaluation.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep {
namespace {

std::int64_t points_of(const std::vector<std::int64_t>& points, const MethodCost& cost, std::size_t m) {
  return points.empty() ? cost.points : (m < points.size() ? points[m] : 0);
}

std::int64_t trace_rows(const storage::StoredPoint& p) {
  return static_cast<std::int64_t>(p.outcome.trace.samples.size() * p.outcome.trace.signals.size());
}

// The writer's CPU seconds for `points`, stored into a scratch results file.
double storage_cpu_seconds(const SweepSpec& spec, const PointGrid& grid, std::vector<storage::StoredPoint> points) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     fmt::format("ctrlsweep-estimate-{}.db", getpid());
  const auto remove = [&] {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix, ec);
  };
  remove();
  double seconds = 0.0;
  try {
    storage::Database db = storage::open_results_database(path.string());
    const std::int64_t sweep_id = storage::register_sweep(db, sweep_definition(spec, grid.size()), {host_name(), 1, 0});
    storage::ResultWriter writer(std::move(db), sweep_id, spec.scenario->family(), spec.scenario->result_columns(), {});
    writer.push(std::move(points));
    seconds = writer.close().storage_cpu_seconds;
  } catch (...) {
    remove();
    throw;
  }
  remove();
  return seconds;
}

}  // namespace

double CostEstimate::cpu_seconds(const std::vector<std::int64_t>& points) const {
  double total = 0.0;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    total += static_cast<double>(points_of(points, methods[m], m)) * methods[m].seconds_per_point;
  }
  return total;
}

double CostEstimate::storage_seconds(const std::vector<std::int64_t>& points) const {
  double rows = 0.0;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    const std::int64_t n = points_of(points, methods[m], m);
    rows += static_cast<double>(n) +
            static_cast<double>(std::min(n, methods[m].traced_points)) * methods[m].trace_rows_per_traced_point;
  }
  return rows * storage_seconds_per_row;
}

double CostEstimate::wall_seconds(int threads, const std::vector<std::int64_t>& points) const {
  const unsigned hardware = std::thread::hardware_concurrency();
  const double cores = hardware > 0 ? hardware : 1.0;
  const double cpu = cpu_seconds(points), storage = storage_seconds(points);
  return std::max({cpu / parallel_threads(threads), (cpu + storage) / cores, storage});
}

CostEstimate estimate_cost(const SweepSpec& spec, const PointGrid& grid, const CostEstimateOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  CostEstimate estimate;
  const std::unique_ptr<ScenarioWorkspace> workspace = spec.scenario->make_workspace();
  const std::int64_t per_method = grid.points_per_method();
  const auto cancelled = [&] { return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed); };
  std::vector<storage::StoredPoint> sampled;  // for the storage measurement
  std::int64_t sampled_rows = 0;
  std::int64_t traced_samples = 0, traced_rows = 0;  // of the current method
  // Evaluates the point as the sweep would (traces where the spec keeps them).
  const auto evaluate = [&](std::int64_t index) {
    storage::StoredPoint p = evaluate_grid_point(spec, grid, index, *workspace, options.cancel);
    const double seconds = p.wall_seconds;
    if (p.outcome.status != "interrupted") {
      if (spec.traces.keeps(index)) {
        ++traced_samples;
        traced_rows += trace_rows(p);
      }
      p.index = static_cast<std::int64_t>(sampled.size());  // distinct rows in the scratch file
      sampled_rows += 1 + trace_rows(p);
      sampled.push_back(std::move(p));
    }
    return seconds;
  };
  for (std::size_t m = 0; m < spec.methods.size(); ++m) {
    MethodCost cost;
    cost.method = spec.methods[m].text;
    cost.points = per_method;
    const std::int64_t first = grid.first_of_method(m), last = first + per_method - 1;
    cost.traced_points = spec.traces.kept_in(first, last);
    traced_samples = traced_rows = 0;
    if (per_method > 0 && !cancelled()) {
      // The middle point first: its cost sets how many more the budget allows. A point
      // cheaper than a millisecond is timed twice (the first run warms the workspace).
      const std::int64_t middle = first + per_method / 2;
      double seconds = evaluate(middle);
      if (seconds < 1e-3) seconds = evaluate(middle);
      double sum = seconds;
      int samples = 1;
      const double budget = options.seconds_per_method - seconds;
      const std::int64_t more = std::min<std::int64_t>(
          {per_method - 1, options.max_samples_per_method - 1,
           budget > 0 ? static_cast<std::int64_t>(budget / std::max(seconds, 1e-9)) : 0});
      for (std::int64_t j = 0; j < more && !cancelled(); ++j) {
        const auto offset = static_cast<std::int64_t>((static_cast<double>(j) + 0.5) * static_cast<double>(per_method) /
                                                      static_cast<double>(more));
        sum += evaluate(first + std::min(offset, per_method - 1));
        ++samples;
      }
      cost.samples = samples;
      cost.seconds_per_point = sum / samples;
      estimate.samples += samples;
      // Kept points are all of them or the grid's first ones: the method's first point is
      // kept whenever any of its points is.
      if (cost.traced_points > 0 && traced_samples == 0 && !cancelled()) evaluate(first);
      if (traced_samples > 0) {
        cost.trace_rows_per_traced_point = static_cast<double>(traced_rows) / static_cast<double>(traced_samples);
      }
    }
    estimate.methods.push_back(cost);
  }
  if (options.measure_storage && sampled_rows > 0 && !cancelled()) {
    try {
      estimate.storage_seconds_per_row =
          storage_cpu_seconds(spec, grid, std::move(sampled)) / static_cast<double>(sampled_rows);
    } catch (const std::exception&) {  // no usable temporary directory: storage is not estimated
      estimate.storage_seconds_per_row = 0.0;
    }
  }
  estimate.sampling_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return estimate;
}

int parallel_threads(int threads) {
  const unsigned cores = std::thread::hardware_concurrency();
  return std::max(1, cores > 0 ? std::min(threads, static_cast<int>(cores)) : threads);
}

}  // namespace ctrlsweep
