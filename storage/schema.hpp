#pragma once
// The results database (SPEC 6): schema, migrations and connection set-up.
//
// Tables (all STRICT):
//   sweeps               one row per sweep name: spec text and hash, the base parameter
//                        set (JSON: every parameter at its fixed or default value; null =
//                        derived), engine version, host, threads, timing, status
//   points               one row per finished point (keyed by its index in the sweep's
//                        grid, which the spec hash pins down): stable key, method, and the point's
//                        grid values as JSON (overlay them on sweeps.base_params for the
//                        full parameter set: see v_points)
//   results_disturbance  typed result columns per family, plus status, message and
//   results_transient    solver statistics (steps, rhs_evaluations, wall_seconds)
//   results_pendubot
//   traces               downsampled time series of selected points (long format)
// Views (public interface): v_disturbance, v_transient, v_pendubot, v_points.
//
// Schema version lives in PRAGMA user_version; migrations run in order, each in its own
// transaction. A database from a newer ctrlsweep is refused, never altered.

#include <string>
#include <string_view>

#include "engine/scenario.hpp"
#include "storage/database.hpp"

namespace ctrlsweep::storage {

inline constexpr int kSchemaVersion = 2;

// Read-write, created if missing; WAL, synchronous = NORMAL, foreign keys on, busy
// timeout; migrated to kSchemaVersion. Throws InputError for a file that is not a
// ctrlsweep database or comes from a newer version.
Database open_results_database(const std::string& path);

// Read-only (query, report, status). The file must exist and be a ctrlsweep database
// of a known version (older versions are readable only after a read-write open migrates
// them: the message says so).
Database open_results_database_readonly(const std::string& path);

// Applies migrations user_version+1 .. target (for tests of the migration path).
void migrate(Database& db, int target = kSchemaVersion);

std::string results_table(Family family);  // "results_transient", ...
std::string view_name(Family family);      // "v_transient", ...

}  // namespace ctrlsweep::storage
