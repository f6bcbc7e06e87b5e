#include "sweeps/point_reuse.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/scenario/engine_version.hpp"
#include "storage/point_reuse.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep {

namespace {

// Calls `found(index, source_row, params_json)`, slab by slab, for every point of the
// shard that the sweep has not stored, wants no traces of, and that a source holds, then
// `slab_done()`; false when a stop was requested on the way.
template <typename Found, typename SlabDone>
bool for_each_reusable(const storage::StoredPointReuse& reuse, const storage::Database& db, std::int64_t sweep_id,
                       const SweepSpec& spec, const PointGrid& grid, const PointReuseOptions& options, Found found,
                       SlabDone slab_done) {
  const std::int64_t shard = options.shard, shard_count = options.shard_count;
  const std::int64_t slots = (grid.size() + shard_count - 1 - shard) / shard_count;
  constexpr std::int64_t kSlab = 65'536;  // slots per step: memory stays flat however large the grid
  std::vector<std::int64_t> candidates;
  std::vector<std::pair<std::int64_t, std::string>> matched;  // (source row, grid values) per candidate; row -1: none
  for (std::int64_t slot = 0; slot < slots; slot += kSlab) {
    if (options.stop_requested && options.stop_requested()) return false;
    const std::int64_t end = std::min(slots, slot + kSlab);
    const std::int64_t first = shard + slot * shard_count, last = shard + (end - 1) * shard_count;
    const std::vector<std::int64_t> stored = storage::stored_point_indices(db, sweep_id, first, last, shard, shard_count);
    candidates.clear();
    auto next_stored = stored.begin();
    for (std::int64_t index = first; index <= last; index += shard_count) {
      if (next_stored != stored.end() && *next_stored == index) {
        ++next_stored;
        continue;
      }
      if (!spec.traces.keeps(index)) candidates.push_back(index);
    }
    matched.assign(candidates.size(), {-1, {}});
    const auto count = static_cast<std::int64_t>(candidates.size());
#pragma omp parallel for num_threads(options.threads) schedule(static)
    for (std::int64_t i = 0; i < count; ++i) {
      try {
        GridPoint point = grid.point(candidates[static_cast<std::size_t>(i)]);
        if (const std::optional<std::int64_t> row = reuse.find(point.key)) {
          matched[static_cast<std::size_t>(i)] = {*row, std::move(point.params_json)};
        }
      } catch (...) {  // left to the run, which records the point's failure
      }
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (matched[i].first >= 0) found(candidates[i], matched[i].first, std::move(matched[i].second));
    }
    slab_done();
  }
  return true;
}

}  // namespace

std::int64_t reuse_stored_points(storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                 const PointGrid& grid, const PointReuseOptions& options) {
  const Scenario& scenario = *spec.scenario;
  const std::vector<std::int64_t> sources = storage::reuse_sources(db, sweep_id, scenario.name(), kEngineVersion);
  if (sources.empty()) return 0;
  const storage::StoredPointReuse reuse(db, sweep_id, scenario.family(), sources);
  if (reuse.empty()) return 0;
  std::int64_t copied = 0;
  std::vector<storage::PointCopy> copies;
  // Each slab's copies are committed together: a stop keeps what was copied.
  (void)for_each_reusable(
      reuse, db, sweep_id, spec, grid, options,
      [&](std::int64_t index, std::int64_t row, std::string&& params) {
        copies.push_back({.point_index = index, .source_row = row, .params_json = std::move(params)});
      },
      [&] {
        copied += reuse.copy(db, copies);
        copies.clear();
      });
  return copied;
}

std::vector<std::int64_t> count_reusable_points(const storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                                const PointGrid& grid, const PointReuseOptions& options) {
  std::vector<std::int64_t> per_method(spec.methods.size(), 0);
  const Scenario& scenario = *spec.scenario;
  const std::vector<std::int64_t> sources = storage::reuse_sources(db, sweep_id, scenario.name(), kEngineVersion);
  if (sources.empty()) return per_method;
  const storage::StoredPointReuse reuse(db, sweep_id, scenario.family(), sources);
  if (reuse.empty()) return per_method;
  (void)for_each_reusable(
      reuse, db, sweep_id, spec, grid, options,
      [&](std::int64_t index, std::int64_t, std::string&&) { ++per_method[grid.method_of(index)]; }, [] {});
  return per_method;
}

}  // namespace ctrlsweep
