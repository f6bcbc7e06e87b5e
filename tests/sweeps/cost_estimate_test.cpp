// The sampled cost estimate: every method sampled within its budget, trace rows per
// traced point as the points really store, the scratch file gone afterwards, and the
// wall-time model's three limits.
#include "sweeps/cost_estimate.hpp"

#include <unistd.h>

#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "sweeps/point_evaluation.hpp"

namespace ctrlsweep {
namespace {

const char* kTwoMethods = R"(
[sweep]
name = "estimate-two-methods"
scenario = "didf_ex1"
methods = ["none", "afc_fixed"]
[solver]
horizon = 0.5
[grid]
w_d = { linspace = [60.0, 140.0, 30] }
)";

TEST(CostEstimate, SamplesEveryMethodWithinItsLimits) {
  const SweepSpec spec = parse_sweep_spec(kTwoMethods, "e.toml");
  const PointGrid grid(spec);
  const CostEstimate e = estimate_cost(spec, grid, {.seconds_per_method = 10.0, .max_samples_per_method = 5,
                                                    .measure_storage = true, .cancel = nullptr});
  ASSERT_EQ(e.methods.size(), 2u);
  int samples = 0;
  for (const MethodCost& c : e.methods) {
    EXPECT_EQ(c.points, 30);
    EXPECT_EQ(c.samples, 5);  // the budget allows more: the cap holds
    EXPECT_GT(c.seconds_per_point, 0.0);
    EXPECT_EQ(c.traced_points, 0);
    EXPECT_EQ(c.trace_rows_per_traced_point, 0.0);
    samples += c.samples;
  }
  EXPECT_EQ(e.samples, samples);
  EXPECT_GT(e.storage_seconds_per_row, 0.0);
  // Linear in the points to compute, method by method.
  const double one = e.cpu_seconds({1, 0}), other = e.cpu_seconds({0, 1});
  EXPECT_DOUBLE_EQ(e.cpu_seconds({3, 7}), 3 * one + 7 * other);
  EXPECT_DOUBLE_EQ(e.cpu_seconds(), 30 * one + 30 * other);
  EXPECT_DOUBLE_EQ(e.storage_seconds({3, 7}), 10 * e.storage_seconds_per_row);
  // The scratch results file is removed.
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(entry.path().filename().string().rfind("ctrlsweep-estimate-" + std::to_string(getpid()) + ".db", 0),
              std::string::npos)
        << entry.path();
  }
}

TEST(CostEstimate, ATinyBudgetStillTimesOnePointPerMethod) {
  const SweepSpec spec = parse_sweep_spec(kTwoMethods, "e.toml");
  const CostEstimate e = estimate_cost(spec, PointGrid(spec), {.seconds_per_method = 0.0, .max_samples_per_method = 64,
                                                               .measure_storage = false, .cancel = nullptr});
  for (const MethodCost& c : e.methods) EXPECT_EQ(c.samples, 1);
  EXPECT_EQ(e.storage_seconds_per_row, 0.0);
}

TEST(CostEstimate, TraceRowsAreWhatATracedPointStores) {
  // One point, traced: the estimate's rows per traced point are that point's samples times
  // its signals, evaluated independently here.
  const SweepSpec spec = parse_sweep_spec(R"(
[sweep]
name = "estimate-traced"
scenario = "transient"
methods = ["cra"]
[grid]
order = [4]
[traces]
keep = "all"
)", "t.toml");
  const PointGrid grid(spec);
  const CostEstimate e = estimate_cost(spec, grid);
  ASSERT_EQ(e.methods.size(), 1u);
  EXPECT_EQ(e.methods[0].traced_points, 1);
  const auto workspace = spec.scenario->make_workspace();
  const storage::StoredPoint p = evaluate_grid_point(spec, grid, 0, *workspace, nullptr);
  const double rows = static_cast<double>(p.outcome.trace.samples.size() * p.outcome.trace.signals.size());
  EXPECT_GT(rows, 0.0);
  EXPECT_EQ(e.methods[0].trace_rows_per_traced_point, rows);
  EXPECT_DOUBLE_EQ(e.storage_seconds(), (1.0 + rows) * e.storage_seconds_per_row);
}

TEST(CostEstimate, WallTimeIsTheLargestOfComputationStorageAndTheirShareOfTheCores) {
  CostEstimate e;
  e.methods.push_back({.method = "m", .points = 100, .traced_points = 0, .samples = 1, .seconds_per_point = 0.01,
                       .trace_rows_per_traced_point = 0.0});
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  // Computation only: spread over the threads that run at once.
  EXPECT_DOUBLE_EQ(e.wall_seconds(1), 1.0);
  EXPECT_DOUBLE_EQ(e.wall_seconds(1024), 1.0 / cores);
  // Storage heavier than computation: the writer's thread bounds the run.
  e.storage_seconds_per_row = 0.05;
  EXPECT_DOUBLE_EQ(e.wall_seconds(1), 5.0);
  EXPECT_EQ(parallel_threads(1), 1);
  EXPECT_EQ(parallel_threads(100000), static_cast<int>(cores));
}

}  // namespace
}  // namespace ctrlsweep
