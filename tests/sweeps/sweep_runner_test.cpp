// The sweep runner end to end on real scenarios: resume without duplicates, results
// independent of the thread count, stop and resume, per-point failures recorded, and
// shards merged into the same results as one run.
#include "sweeps/sweep_runner.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "storage/merge.hpp"
#include "storage/schema.hpp"
#include "sweeps/run_owner.hpp"
#include "tests/sweeps/runner_test_support.hpp"

namespace ctrlsweep {
namespace {

const char* kTransient = R"(
[sweep]
name = "cra-grid"
scenario = "transient"
methods = ["cra", "cdm"]
[grid]
order = [3, 4, 5, 6]
tau = [0.5, 1.0, 2.0]
[traces]
keep = "first:2"
)";

const char* kDisturbance = R"(
[sweep]
name = "ex1-small"
scenario = "didf_ex1"
methods = ["none", "didf_averaged", "afc_fixed", "didf"]
[solver]
horizon = 0.5
[grid]
w_d = { linspace = [80.0, 120.0, 5] }
)";

RunOptions quiet(int threads) {
  RunOptions o;
  o.threads = threads;
  return o;
}

TEST(SweepRunner, RerunInsertsNothingAndKeepsTraces) {
  const std::string path = temp_db("rerun");
  const SweepSpec spec = parse_sweep_spec(kTransient, "t.toml");
  const RunSummary first = run_sweep(spec, path, quiet(2));
  EXPECT_EQ(first.total_points, 24);
  EXPECT_EQ(first.computed, 24);
  EXPECT_FALSE(first.interrupted);
  const auto before = snapshot(path, "v_transient");
  const RunSummary second = run_sweep(spec, path, quiet(2));
  EXPECT_EQ(second.already_stored, 24);
  EXPECT_EQ(second.computed, 0);
  EXPECT_EQ(snapshot(path, "v_transient"), before);
  storage::Database db = storage::open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_int("SELECT count(DISTINCT point_index) FROM traces"), 2);
  EXPECT_EQ(db.scalar_text("SELECT status FROM sweeps").value_or(""), "finished");
  // A plain run computed every point on this host, as rank 0.
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE rank = 0 AND host = '" + host_name() + "'"), 24);
  // The trace of point 0 (CRA, order 3, tau 0.5) settles at the DC gain 1.
  const auto last = db.scalar_text(
      "SELECT value FROM traces WHERE point_index = 0 AND signal = 'y' ORDER BY sample DESC LIMIT 1");
  ASSERT_TRUE(last.has_value());
  EXPECT_NEAR(std::stod(*last), 1.0, 1e-3);
}

TEST(SweepRunner, MetricsAreIdenticalWithOneAndTwoThreads) {
  const SweepSpec spec = parse_sweep_spec(kDisturbance, "d.toml");
  const std::string one = temp_db("threads1"), two = temp_db("threads2");
  run_sweep(spec, one, quiet(1));
  run_sweep(spec, two, quiet(2));
  const auto a = snapshot(one, "v_disturbance"), b = snapshot(two, "v_disturbance");
  EXPECT_EQ(a.size(), 20u);
  EXPECT_EQ(a, b);
}

TEST(SweepRunner, StopRequestEndsCleanlyAndTheSameRunResumes) {
  const SweepSpec spec = parse_sweep_spec(kDisturbance, "d.toml");
  const std::string reference = temp_db("stop_reference"), path = temp_db("stop");
  run_sweep(spec, reference, quiet(2));
  std::atomic<bool> stop{true};  // already requested: nothing may be computed
  RunOptions options = quiet(2);
  options.stop = &stop;
  const RunSummary stopped = run_sweep(spec, path, options);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.computed, 0);
  {
    storage::Database db = storage::open_results_database_readonly(path);
    EXPECT_EQ(db.scalar_text("SELECT status FROM sweeps").value_or(""), "interrupted");
  }
  stop = false;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    stop = true;
  });
  const RunSummary partial = run_sweep(spec, path, options);
  stopper.join();
  stop = false;
  const RunSummary rest = run_sweep(spec, path, options);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(partial.computed + rest.computed, 20);
  EXPECT_EQ(snapshot(path, "v_disturbance"), snapshot(reference, "v_disturbance"));
}

// Which points are stored is read chunk by chunk (65,536 shard slots each), so a resumed
// run across several chunks must skip exactly the stored ones; and a stop is honoured at
// once even on a grid of billions of points (the loop used to visit every slot).
TEST(SweepRunner, ResumeAcrossChunksComputesEveryPointOnceAndAStopIsImmediate) {
  const SweepSpec spec = parse_sweep_spec(R"(
[sweep]
name = "many"
scenario = "transient"
methods = ["cra"]
[grid]
order = [3, 4, 5, 6, 7]
tau = { logspace = [-1.0, 1.0, 30000] }
)",
                                          "many.toml");
  const std::string path = temp_db("chunks");
  std::atomic<bool> stop{false};
  RunOptions options = quiet(2);
  options.stop = &stop;
  // Every third point stored first, in every chunk.
  RunOptions third = options;
  third.shard_index = 1;
  third.shard_count = 3;
  const RunSummary partial = run_sweep(spec, path, third);
  EXPECT_EQ(partial.computed, 50000);
  const RunSummary rest = run_sweep(spec, path, options);
  EXPECT_EQ(rest.already_stored, 50000);
  EXPECT_EQ(rest.computed, 100000);
  EXPECT_EQ(rest.skipped_present, 0);
  {
    storage::Database db = storage::open_results_database_readonly(path);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_transient"), 150000);
  }

  const SweepSpec huge = parse_sweep_spec(R"(
[sweep]
name = "huge"
scenario = "didf_ex1"
methods = ["none"]
[grid]
w_d = { linspace = [50.0, 150.0, 100000] }
l = { linspace = [0.5, 2.0, 40000] }
)",
                                          "huge.toml");
  stop = true;
  const RunSummary stopped = run_sweep(huge, temp_db("huge"), options);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.computed, 0);
  EXPECT_EQ(stopped.total_points, 4'000'000'000);
}

TEST(SweepRunner, PointFailuresAreRecordedAndTheSweepGoesOn) {
  const std::string path = temp_db("failures");
  const SweepSpec spec = parse_sweep_spec(R"(
[sweep]
name = "ex2-kc"
scenario = "didf_ex2"
methods = ["none"]
[grid]
kc = [5.0, 50.0]
)", "f.toml");
  const RunSummary s = run_sweep(spec, path, quiet(2));
  EXPECT_EQ(s.computed, 2);
  EXPECT_EQ(s.failed, 1);
  storage::Database db = storage::open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_text("SELECT status FROM v_disturbance WHERE kc = 50").value_or(""), "unstable_nominal");
  EXPECT_NE(db.scalar_text("SELECT message FROM v_disturbance WHERE kc = 50").value_or("").find("2.46"),
            std::string::npos);
  EXPECT_EQ(db.scalar_text("SELECT status FROM v_disturbance WHERE kc = 5").value_or(""), "ok");

  const SweepSpec unstable = parse_sweep_spec(R"(
[sweep]
name = "cra-low-alpha"
scenario = "transient"
methods = ["cra"]
[fixed]
order = 8
[grid]
alpha = [1.2, 2.45]
)", "u.toml");
  run_sweep(unstable, path, quiet(1));
  EXPECT_EQ(db.scalar_text("SELECT status FROM v_transient WHERE abs(alpha - 1.2) < 1e-9").value_or(""), "unstable");
  EXPECT_EQ(db.scalar_int("SELECT stable FROM v_transient WHERE abs(alpha - 1.2) < 1e-9"), 0);
  EXPECT_EQ(db.scalar_text("SELECT status FROM v_transient WHERE abs(alpha - 2.45) < 1e-9").value_or(""), "ok");
}

TEST(SweepRunner, ADifferentGridUnderTheSameNameIsRefusedAndNothingIsWritten) {
  const std::string path = temp_db("rename");
  run_sweep(parse_sweep_spec(kTransient, "t.toml"), path, quiet(1));
  std::string changed = kTransient;
  changed.replace(changed.find("tau = [0.5, 1.0, 2.0]"), 21, "tau = [0.5, 1.0, 3.0]");
  const auto before = snapshot(path, "v_transient");
  EXPECT_THROW(run_sweep(parse_sweep_spec(changed, "t2.toml"), path, quiet(1)), InputError);
  EXPECT_EQ(snapshot(path, "v_transient"), before);
}

TEST(SweepRunner, ShardsMergeIntoTheSameResultsAsOneRun) {
  const SweepSpec spec = parse_sweep_spec(kTransient, "t.toml");
  const std::string whole = temp_db("whole"), a = temp_db("shard_a"), b = temp_db("shard_b"), out = temp_db("merged");
  run_sweep(spec, whole, quiet(2));
  RunOptions shard = quiet(1);
  shard.shard_count = 2;
  shard.shard_index = 0;
  EXPECT_EQ(run_sweep(spec, a, shard).computed, 12);
  shard.shard_index = 1;
  EXPECT_EQ(run_sweep(spec, b, shard).computed, 12);
  {
    storage::Database db = storage::open_results_database(out);
    const storage::MergeSummary m = storage::merge_databases(db, {a, b});
    EXPECT_EQ(m.points_added, 24);
    EXPECT_EQ(m.sweeps_created, 1);
    const storage::MergeSummary again = storage::merge_databases(db, {a, b});  // idempotent
    EXPECT_EQ(again.points_added, 0);
    EXPECT_EQ(again.points_already_present, 24);
    EXPECT_EQ(db.scalar_text("SELECT status FROM sweeps").value_or(""), "finished");
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM traces"), static_cast<std::int64_t>(
        storage::open_results_database_readonly(whole).scalar_int("SELECT count(*) FROM traces")));
  }
  EXPECT_EQ(snapshot(out, "v_transient"), snapshot(whole, "v_transient"));
}

}  // namespace
}  // namespace ctrlsweep
