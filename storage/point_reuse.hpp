#pragma once
// Reuse of stored points across sweeps. A point's stable key (sweeps/point_key.hpp)
// covers the scenario, the engine version and every parameter value (and, where the
// scenario's schema says it matters, whether a value was given), so two sweeps of a file
// that share a key computed the same thing: when a grid is extended under a new name, or
// a spec renamed, the points another sweep already stored with status `ok` are copied
// into the new sweep instead of being computed again. The copy keeps the metrics, the
// step counts, the evaluation time and where the point was computed (host, rank), takes
// the new sweep's grid values (`params`) and point index, and names, in `reused_from`,
// the sweep that computed it. Failed points are not reused (a failure may depend on a
// limit that the new run does not share), nor are the points a new sweep wants traces of
// (its trace settings are not part of the key).
//
// StoredPointReuse reads the keys of the source sweeps' ok points into memory once (one
// scan of their rows, ~100 bytes per point), so that finding a candidate costs a hash
// lookup and the whole reuse is linear in the points involved. Not copyable; use from
// one thread.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/scenario/scenario.hpp"
#include "storage/database.hpp"

namespace ctrlsweep::storage {

// The sweeps of the file other than `sweep_id` whose points may be reused by it: same
// scenario and engine version (the key's first fields; anything else cannot match).
std::vector<std::int64_t> reuse_sources(const Database& db, std::int64_t sweep_id, std::string_view scenario,
                                        std::string_view engine_version);

// A point of the new sweep and the stored row it copies.
struct PointCopy {
  std::int64_t point_index = 0;
  std::int64_t source_row = 0;  // rowid of the source row
  std::string params_json;      // the new sweep's grid values of the point
};

class StoredPointReuse {
 public:
  // `sources` as reuse_sources() gives them; `family` is the sweep's. Reads the keys.
  StoredPointReuse(const Database& db, std::int64_t sweep_id, Family family, const std::vector<std::int64_t>& sources);
  StoredPointReuse(const StoredPointReuse&) = delete;
  StoredPointReuse& operator=(const StoredPointReuse&) = delete;

  bool empty() const { return rows_.empty(); }  // no source point: nothing to reuse
  // The rowid of a stored ok point with this key, if a source has one.
  std::optional<std::int64_t> find(const std::string& key) const;
  // Copies the rows in one write transaction (a point stored in the sweep meanwhile, by
  // another process, is left as it is); returns how many were copied.
  std::int64_t copy(Database& db, const std::vector<PointCopy>& copies) const;

 private:
  std::int64_t sweep_id_;
  Family family_;
  std::unordered_map<std::string, std::int64_t> rows_;  // key -> source rowid
};

}  // namespace ctrlsweep::storage
