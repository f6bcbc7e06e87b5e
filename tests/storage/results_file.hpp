#pragma once
// A results database holding one registered sweep (no points), for tests that need a
// real file of the current schema.
#include <filesystem>
#include <string>

#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep::storage {

inline void make_results_file(const std::filesystem::path& path, const std::string& sweep,
                              const std::string& base_params = "{}") {
  Database db = open_results_database(path.string());
  SweepDefinition d;
  d.name = sweep;
  d.scenario = "transient";
  d.family = "transient";
  d.spec_hash = "h-" + sweep;
  d.base_params = base_params;
  d.grid = "{}";
  d.engine_version = "2";
  d.total_points = 3;
  (void)register_sweep(db, d, RunContext{"host", 1, 0});
  db.execute("PRAGMA wal_checkpoint(TRUNCATE)");
}

}  // namespace ctrlsweep::storage
