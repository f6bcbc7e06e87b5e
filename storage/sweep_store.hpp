#pragma once
// Bookkeeping of sweeps in a results database: registering a sweep (or finding the one a
// resumed run continues), which points are already stored, run start/end, and the
// per-sweep progress that `ctrlsweep status` prints.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "storage/database.hpp"
#include "storage/schema.hpp"

namespace ctrlsweep::storage {

struct SweepDefinition {
  std::string name;
  std::string scenario;
  std::string family;
  std::string description;
  std::string spec_path;
  std::string spec_text;
  std::string spec_hash;     // of the grid's meaning (scenario, values, engine version)
  std::string base_params;   // JSON object
  std::string grid;          // JSON description of methods and axes
  std::string engine_version;
  std::int64_t total_points = 0;
};

struct RunContext {
  std::string host;
  int threads = 1;
  std::int64_t process_id = 0;  // of the run, recorded while it runs (0: not recorded)
};

// The id of the sweep named definition.name, if the file has one. Throws InputError when
// that name holds a different grid or engine version (the message says what to do).
std::optional<std::int64_t> find_compatible_sweep(const Database& db, const SweepDefinition& definition);

// Inserts the sweep, or returns the id of the existing sweep of that name when it has the
// same spec hash and engine version. Throws InputError (database untouched) when the name
// is taken by a different grid or engine version.
std::int64_t register_sweep(Database& db, const SweepDefinition& definition, const RunContext& context);

// The point indices in [first, last] with index % shard_count == shard that have a
// stored result, ascending. A run asks chunk by chunk, so its memory for resume
// bookkeeping does not grow with the grid.
std::vector<std::int64_t> stored_point_indices(const Database& db, std::int64_t sweep_id, std::int64_t first,
                                               std::int64_t last, std::int64_t shard = 0, std::int64_t shard_count = 1);

// How many points with index % shard_count == shard in [first, last] have a stored result.
std::int64_t count_stored_points(const Database& db, std::int64_t sweep_id, std::int64_t shard = 0,
                                 std::int64_t shard_count = 1, std::int64_t first = 0,
                                 std::int64_t last = kPointsPerSweep - 1);

double sweep_elapsed_seconds(const Database& db, std::int64_t sweep_id);

// status: finished when every point is stored, otherwise `status_if_incomplete`.
void end_sweep_run(Database& db, std::int64_t sweep_id, double elapsed_seconds,
                   const std::string& status_if_incomplete);

struct SweepProgress {
  std::int64_t id = 0;
  std::string name, scenario, family, status, host, created_at, updated_at, finished_at;
  std::int64_t total = 0, ok = 0, failed = 0;
  std::int64_t reused = 0;  // of ok: copied from other sweeps, not computed by this one
  int threads = 0;
  double elapsed_seconds = 0.0;
  std::int64_t owner_pid = 0;  // the running process (with host) while status is running; 0 when none
  std::int64_t pending() const { return total - ok - failed; }
  // Points computed per second of the sweep's runs (reused points cost no computation).
  double rate() const {
    return elapsed_seconds > 0 ? static_cast<double>(ok + failed - reused) / elapsed_seconds : 0.0;
  }
};

std::vector<SweepProgress> sweep_progress(const Database& db);

// Current UTC time as ISO 8601 ("2026-12-13T10:59:42Z").
std::string utc_now();

}  // namespace ctrlsweep::storage
