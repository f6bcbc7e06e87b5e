#include "sweeps/point_reuse.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "engine/engine_version.hpp"
#include "storage/point_reuse.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep {

namespace {

// Offers every point of the shard that the sweep has not stored and wants no traces of;
// false when a stop was requested on the way.
bool offer_candidates(storage::StoredPointReuse& reuse, const storage::Database& db, std::int64_t sweep_id,
                      const SweepSpec& spec, const PointGrid& grid, const PointReuseOptions& options) {
  const std::int64_t shard = options.shard, shard_count = options.shard_count;
  const std::int64_t slots = (grid.size() + shard_count - 1 - shard) / shard_count;
  constexpr std::int64_t kSlab = 65'536;  // slots per step: memory stays flat however large the grid
  std::vector<std::int64_t> candidates;
  std::vector<std::pair<std::string, std::string>> keyed;  // (key, grid values) per candidate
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
    keyed.assign(candidates.size(), {});
    const auto count = static_cast<std::int64_t>(candidates.size());
#pragma omp parallel for num_threads(options.threads) schedule(static)
    for (std::int64_t i = 0; i < count; ++i) {
      try {
        GridPoint point = grid.point(candidates[static_cast<std::size_t>(i)]);
        keyed[static_cast<std::size_t>(i)] = {std::move(point.key), std::move(point.params_json)};
      } catch (...) {  // left to the run, which records the point's failure
      }
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!keyed[i].first.empty()) reuse.offer(candidates[i], keyed[i].first, keyed[i].second);
    }
  }
  return true;
}

}  // namespace

std::int64_t reuse_stored_points(storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                 const PointGrid& grid, const PointReuseOptions& options) {
  const Scenario& scenario = *spec.scenario;
  std::vector<std::int64_t> sources = storage::reuse_sources(db, sweep_id, scenario.name(), kEngineVersion);
  if (sources.empty()) return 0;
  storage::StoredPointReuse reuse(db, sweep_id, scenario.family(), std::move(sources));
  if (!offer_candidates(reuse, db, sweep_id, spec, grid, options)) return 0;
  return reuse.copy();
}

std::vector<std::int64_t> count_reusable_points(storage::Database& db, std::int64_t sweep_id, const SweepSpec& spec,
                                                const PointGrid& grid, const PointReuseOptions& options) {
  std::vector<std::int64_t> per_method(spec.methods.size(), 0);
  const Scenario& scenario = *spec.scenario;
  std::vector<std::int64_t> sources = storage::reuse_sources(db, sweep_id, scenario.name(), kEngineVersion);
  if (sources.empty()) return per_method;
  storage::StoredPointReuse reuse(db, sweep_id, scenario.family(), std::move(sources));
  if (!offer_candidates(reuse, db, sweep_id, spec, grid, options)) return per_method;
  for (const auto& [block, count] : reuse.count_by_block(grid.points_per_method())) {
    if (block >= 0 && static_cast<std::size_t>(block) < per_method.size()) per_method[static_cast<std::size_t>(block)] = count;
  }
  return per_method;
}

}  // namespace ctrlsweep
