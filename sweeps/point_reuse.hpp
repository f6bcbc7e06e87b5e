#pragma once
// reuse_stored_points(): before a run computes anything, copies into its sweep the
// points of its shard that another sweep of the same file already stored under the same
// stable key (what is reused and what is not: storage/point_reuse.hpp). This is what
// makes extending a grid under a new sweep name, or renaming a spec, cost only the new
// points. Points the spec wants traces of are computed, not copied.

#include <cstdint>
#include <functional>
#include <vector>

#include "storage/database.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

struct PointReuseOptions {
  std::int64_t shard = 0;  // the run's shard: index % shard_count == shard
  std::int64_t shard_count = 1;
  int threads = 1;         // threads that compute the candidates' keys
  std::function<bool()> stop_requested;  // checked between slabs; a stop copies nothing
};

// Returns how many points were copied. `db` is the run's read-write connection.
std::int64_t reuse_stored_points(storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                 const PointGrid& grid, const PointReuseOptions& options);

// How many points of each method (in the spec's order) reuse_stored_points() would copy;
// writes nothing (a read-only connection will do). `sweep_id` 0: a sweep not in the file.
std::vector<std::int64_t> count_reusable_points(const storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                                const PointGrid& grid, const PointReuseOptions& options);

}  // namespace ctrlsweep
