#pragma once
// Reuse of stored points across sweeps. A point's stable key (sweeps/point_key.hpp)
// covers the scenario, the engine version and every parameter value, so two sweeps of a
// file that share a key computed the same thing: when a grid is extended under a new
// name, or a spec renamed, the points another sweep already stored with status `ok` are
// copied into the new sweep instead of being computed again. The copy keeps the metrics,
// the step counts, the evaluation time and where the point was computed (host, rank),
// takes the new sweep's grid values (`params`) and names, in `reused_from`, the sweep that
// computed it. Failed points are not reused (a failure may depend on a limit that the new
// run does not share), nor are the points a new sweep wants traces of (its trace settings
// are not part of the key).
//
// StoredPointReuse collects the candidate points of a run (offer()), then copies every
// one that another sweep holds in one write transaction (copy()), or counts them
// (count_by_block(), for `run --check`). Offered points are kept
// in a temporary table of the connection, not in memory; offering takes no lock on the
// file. Not copyable; use from one thread.

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scenario.hpp"
#include "storage/database.hpp"

namespace ctrlsweep::storage {

// The sweeps of the file other than `sweep_id` whose points may be reused by it: same
// scenario and engine version (the key's first fields; anything else cannot match).
std::vector<std::int64_t> reuse_sources(const Database& db, std::int64_t sweep_id, std::string_view scenario,
                                        std::string_view engine_version);

class StoredPointReuse {
 public:
  // `sources` as reuse_sources() gives them (not empty); `family` is the sweep's.
  StoredPointReuse(Database& db, std::int64_t sweep_id, Family family, std::vector<std::int64_t> sources);
  ~StoredPointReuse();
  StoredPointReuse(const StoredPointReuse&) = delete;
  StoredPointReuse& operator=(const StoredPointReuse&) = delete;

  // A point of the sweep that is not stored yet: its index, key and grid values.
  void offer(std::int64_t point_index, std::string_view key, std::string_view params_json);
  // Copies the offered points that a source sweep stored with status ok (a point stored in
  // the sweep meanwhile, by another process, is left as it is); returns how many.
  std::int64_t copy();
  // How many of the offered points copy() would copy, per block of `block_size`
  // consecutive indices (key: index / block_size; blocks without any are left out).
  // Writes nothing to the file: works on a read-only connection.
  std::map<std::int64_t, std::int64_t> count_by_block(std::int64_t block_size);

 private:
  void close_offers();
  // "FROM ... WHERE ...": each offered point joined to the source rows that hold its key.
  std::string matches_sql() const;
  Database& db_;
  std::int64_t sweep_id_;
  Family family_;
  std::vector<std::int64_t> sources_;
  Statement insert_offer_;
  bool offering_ = false;
  std::int64_t offers_in_transaction_ = 0;
};

}  // namespace ctrlsweep::storage
