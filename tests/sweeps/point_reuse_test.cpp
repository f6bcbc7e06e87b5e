// Reuse of stored points across sweeps: an extended grid under a new name computes only
// its new points, with every stored value what a fresh run of the extended grid gives;
// points wanted with traces and failed points are computed again; reuse survives a merge.
#include "sweeps/point_reuse.hpp"

#include <string>

#include <gtest/gtest.h>

#include "engine/scenario/engine_version.hpp"
#include "storage/merge.hpp"
#include "storage/point_reuse.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "sweeps/sweep_runner.hpp"
#include "tests/sweeps/runner_test_support.hpp"

namespace ctrlsweep {
namespace {

// Example 1 over the disturbance frequency, 21 or 41 values over the same range: the
// 41-value grid holds the 21 values (every other one), bit for bit.
std::string frequency_spec(const std::string& name, int frequencies, const std::string& extra = "") {
  return R"(
[sweep]
name = ")" + name + R"("
scenario = "didf_ex1"
methods = ["none", "didf_averaged", "afc_fixed"]
[solver]
horizon = 0.5
[grid]
w_d = { linspace = [50.0, 150.0, )" + std::to_string(frequencies) + "] }\n" + extra;
}

RunOptions quiet() {
  RunOptions o;
  o.threads = 2;
  return o;
}

// What v_points says of a sweep's points, reuse provenance left out.
std::map<std::string, std::string> point_rows(const std::string& path, const std::string& sweep) {
  const std::string view = "(SELECT sweep, point_index, point_key, method, parameters, grid_values FROM v_points "
                           "WHERE sweep = '" + sweep + "')";
  return snapshot(path, view);
}

std::map<std::string, std::string> result_rows(const std::string& path, const std::string& sweep) {
  return snapshot(path, "(SELECT * FROM v_disturbance WHERE sweep = '" + sweep + "')");
}

TEST(PointReuse, ExtendingTheFrequencyGridComputesOnlyTheNewPoints) {
  const std::string path = temp_db("reuse_extend"), fresh = temp_db("reuse_fresh");
  const RunSummary coarse = run_sweep(parse_sweep_spec(frequency_spec("ex1-w21", 21), "a.toml"), path, quiet());
  EXPECT_EQ(coarse.computed, 63);
  EXPECT_EQ(coarse.reused, 0);  // nothing to reuse in a new file

  const SweepSpec extended = parse_sweep_spec(frequency_spec("ex1-w41", 41), "b.toml");
  const RunSummary fine = run_sweep(extended, path, quiet());
  EXPECT_EQ(fine.total_points, 123);
  EXPECT_EQ(fine.already_stored, 0);
  EXPECT_EQ(fine.reused, 63);
  EXPECT_EQ(fine.computed, 60);  // the 20 new frequencies of each method
  EXPECT_FALSE(fine.interrupted);

  run_sweep(extended, fresh, quiet());
  EXPECT_EQ(result_rows(path, "ex1-w41"), result_rows(fresh, "ex1-w41"));
  EXPECT_EQ(point_rows(path, "ex1-w41"), point_rows(fresh, "ex1-w41"));
  // The coarse sweep is unchanged, and both views agree on what was copied.
  EXPECT_EQ(result_rows(path, "ex1-w21").size(), 63u);

  storage::Database db = storage::open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w41' AND reused_from = 'ex1-w21'"), 63);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w41' AND reused_from IS NULL"), 60);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w21' AND reused_from IS NOT NULL"), 0);
  // Reused points sit at the extended grid's indices, with its grid values.
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points AS a JOIN v_points AS b USING (point_key) "
                          "WHERE a.sweep = 'ex1-w21' AND b.sweep = 'ex1-w41' AND a.point_index = b.point_index"),
            1);  // only the first point (w_d = 50 rad/s under method none) has the same index in both
  EXPECT_EQ(db.scalar_text("SELECT status FROM sweeps WHERE name = 'ex1-w41'").value_or(""), "finished");

  for (const storage::SweepProgress& p : storage::sweep_progress(db)) {
    EXPECT_EQ(p.reused, p.name == "ex1-w41" ? 63 : 0) << p.name;
  }

  // A third sweep with the same points reuses every one of them, and a rerun of the
  // extended sweep finds all stored.
  const RunSummary renamed = run_sweep(parse_sweep_spec(frequency_spec("ex1-w41-copy", 41), "c.toml"), path, quiet());
  EXPECT_EQ(renamed.reused, 123);
  EXPECT_EQ(renamed.computed, 0);
  // Copies name the sweep that computed the point, not the one copied from.
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w41-copy' AND reused_from = 'ex1-w21'"), 63);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w41-copy' AND reused_from = 'ex1-w41'"), 60);
  const RunSummary again = run_sweep(extended, path, quiet());
  EXPECT_EQ(again.already_stored, 123);
  EXPECT_EQ(again.reused, 0);
  EXPECT_EQ(again.computed, 0);
}

TEST(PointReuse, AnotherAxisLayoutReusesThePointsWithItsOwnGridValues) {
  // A_d = 1 is the default: as an axis of one value it changes no point's key, only what
  // the sweep lists as its grid values.
  const std::string path = temp_db("reuse_layout"), fresh = temp_db("reuse_layout_fresh");
  run_sweep(parse_sweep_spec(frequency_spec("ex1-w21", 21), "a.toml"), path, quiet());
  const SweepSpec layout = parse_sweep_spec(frequency_spec("ex1-w21-amplitude", 21, "A_d = [1.0]\n"), "b.toml");
  const RunSummary s = run_sweep(layout, path, quiet());
  EXPECT_EQ(s.reused, 63);
  EXPECT_EQ(s.computed, 0);
  run_sweep(layout, fresh, quiet());
  EXPECT_EQ(point_rows(path, "ex1-w21-amplitude"), point_rows(fresh, "ex1-w21-amplitude"));
  EXPECT_EQ(result_rows(path, "ex1-w21-amplitude"), result_rows(fresh, "ex1-w21-amplitude"));
  storage::Database db = storage::open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w21-amplitude' AND "
                          "json_extract(grid_values, '$.A_d') = 1"),
            63);
}

TEST(PointReuse, PointsWantedWithTracesAreComputed) {
  const std::string path = temp_db("reuse_traces");
  run_sweep(parse_sweep_spec(frequency_spec("ex1-w21", 21), "a.toml"), path, quiet());
  const RunSummary traced = run_sweep(
      parse_sweep_spec(frequency_spec("ex1-w21-traced", 21, "[traces]\nkeep = \"first:3\"\n"), "b.toml"), path, quiet());
  EXPECT_EQ(traced.reused, 60);
  EXPECT_EQ(traced.computed, 3);
  storage::Database db = storage::open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_int("SELECT count(DISTINCT point_index) FROM traces WHERE sweep_id = "
                          "(SELECT id FROM sweeps WHERE name = 'ex1-w21-traced')"),
            3);
}

TEST(PointReuse, FailedPointsAreComputedAgain) {
  const std::string path = temp_db("reuse_failed");
  const auto spec = [](const std::string& name) {
    return parse_sweep_spec(R"(
[sweep]
name = ")" + name + R"("
scenario = "didf_ex2"
methods = ["none"]
[grid]
kc = [5.0, 50.0]
)", "f.toml");
  };
  const RunSummary first = run_sweep(spec("ex2-kc"), path, quiet());
  EXPECT_EQ(first.failed, 1);  // kc = 50: unstable nominal loop
  const RunSummary second = run_sweep(spec("ex2-kc-again"), path, quiet());
  EXPECT_EQ(second.reused, 1);
  EXPECT_EQ(second.computed, 1);
  EXPECT_EQ(second.failed, 1);
}

TEST(PointReuse, OtherEnginesAndScenariosAreNotSources) {
  const std::string path = temp_db("reuse_sources");
  run_sweep(parse_sweep_spec(frequency_spec("ex1-w21", 21), "a.toml"), path, quiet());
  const storage::Database db = storage::open_results_database_readonly(path);
  const std::int64_t id = db.scalar_int("SELECT id FROM sweeps WHERE name = 'ex1-w21'");
  EXPECT_EQ(storage::reuse_sources(db, id + 1, "didf_ex1", "0").size(), 0u);
  EXPECT_EQ(storage::reuse_sources(db, id + 1, "didf_ex2", kEngineVersion).size(), 0u);
  EXPECT_EQ(storage::reuse_sources(db, id, "didf_ex1", kEngineVersion).size(), 0u);  // not itself
  EXPECT_EQ(storage::reuse_sources(db, id + 1, "didf_ex1", kEngineVersion).size(), 1u);
}

TEST(PointReuse, AMergedFileKeepsWhatWasReused) {
  const std::string shard = temp_db("reuse_shard"), merged = temp_db("reuse_merged");
  run_sweep(parse_sweep_spec(frequency_spec("ex1-w21", 21), "a.toml"), shard, quiet());
  run_sweep(parse_sweep_spec(frequency_spec("ex1-w41", 41), "b.toml"), shard, quiet());
  {
    storage::Database out = storage::open_results_database(merged);
    storage::merge_databases(out, {shard});
  }
  storage::Database db = storage::open_results_database_readonly(merged);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE sweep = 'ex1-w41' AND reused_from = 'ex1-w21'"), 63);
}

}  // namespace
}  // namespace ctrlsweep
