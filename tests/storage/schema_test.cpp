// The results database (SPEC 6): STRICT tables, WAL, user_version migrations, the public
// views with the columns the spec names.
#include "storage/schema.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/input_error.hpp"

namespace ctrlsweep::storage {
namespace {

std::string temp_db(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("ctrlsweep_test_" + name + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + ext);
  return path.string();
}

std::vector<std::string> columns_of(const Database& db, const std::string& table) {
  std::vector<std::string> names;
  Statement s = db.prepare("SELECT name FROM pragma_table_info(?)");
  s.bind(1, table);
  while (s.step()) names.push_back(s.column_text(0));
  return names;
}

TEST(Schema, NewDatabaseIsWalStrictAndCurrent) {
  const std::string path = temp_db("schema_new");
  Database db = open_results_database(path);
  EXPECT_EQ(db.scalar_int("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(db.scalar_text("PRAGMA journal_mode").value_or(""), "wal");
  EXPECT_EQ(db.scalar_int("PRAGMA foreign_keys"), 1);
  Statement tables = db.prepare("SELECT name, strict FROM pragma_table_list WHERE schema = 'main' AND type = 'table' "
                                "AND name NOT LIKE 'sqlite_%'");
  int count = 0;
  while (tables.step()) {
    EXPECT_EQ(tables.column_int(1), 1) << tables.column_text(0) << " is not STRICT";
    ++count;
  }
  EXPECT_EQ(count, 6);  // sweeps, points, traces, three results tables
  // STRICT: a text in a REAL column is refused, not silently stored.
  EXPECT_THROW(db.execute("INSERT INTO sweeps (name, scenario, family, description, spec_path, spec_text, spec_hash, "
                          "base_params, grid, engine_version, total_points, host, threads, created_at, status, "
                          "elapsed_seconds) VALUES ('x','s','transient','','','','','{}','{}','1',1,'h',1,'now',"
                          "'running','soon')"),
               StorageError);
}

TEST(Schema, ViewsHaveTheColumnsTheSpecNames) {
  const std::string path = temp_db("schema_views");
  const Database db = open_results_database(path);
  const auto has_all = [&](const std::string& view, std::vector<std::string> wanted) {
    const std::vector<std::string> got = columns_of(db, view);
    for (const auto& w : wanted) {
      EXPECT_NE(std::find(got.begin(), got.end(), w), got.end()) << view << " lacks " << w;
    }
  };
  has_all("v_disturbance", {"sweep", "point_key", "scenario", "method", "w_d", "w0", "l", "kp", "kq", "injection",
                            "residual_amplitude", "baseline_amplitude", "attenuation_db", "peak_error",
                            "convergence_time", "effort_rms", "w_hat_final", "status"});
  has_all("v_transient", {"sweep", "point_key", "design", "base", "order", "k", "scaling", "alpha", "tau",
                          "overshoot_pct", "rise_time", "settling_time", "peak_time", "undershoot_pct", "bandwidth",
                          "monotone_magnitude", "stable", "status"});
  has_all("v_pendubot", {"sweep", "linearization", "design", "k", "k1", "k2", "k3", "k4", "overshoot_pct",
                         "settling_time", "peak_u", "status"});
  has_all("v_points", {"sweep", "point_key", "method", "parameters"});
}

TEST(Schema, OlderDatabaseIsMigratedAndNewerRefused) {
  const std::string path = temp_db("schema_migrate");
  {
    Database db(path, Database::Mode::kReadWriteCreate);
    migrate(db, 1);  // a database as the first schema version left it: tables, no views
    EXPECT_EQ(db.scalar_int("PRAGMA user_version"), 1);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sqlite_schema WHERE type = 'view'"), 0);
    db.execute("INSERT INTO sweeps (name, scenario, family, description, spec_path, spec_text, spec_hash, base_params, "
               "grid, engine_version, total_points, host, threads, created_at, status) VALUES ('kept', 'transient', "
               "'transient', '', '', '', 'h', '{}', '{}', '1', 1, 'h', 1, 'now', 'finished')");
  }
  EXPECT_THROW(open_results_database_readonly(path), InputError);  // says: migrate first
  {
    const Database db = open_results_database(path);
    EXPECT_EQ(db.scalar_int("PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sqlite_schema WHERE type = 'view'"), 4);
    EXPECT_EQ(db.scalar_text("SELECT name FROM sweeps").value_or(""), "kept");  // nothing lost
  }
  {
    Database db(path, Database::Mode::kReadWrite);
    db.execute("PRAGMA user_version = 99");
  }
  try {
    (void)open_results_database(path);
    ADD_FAILURE() << "a newer schema was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST(Schema, ForeignFilesAreRefused) {
  const std::string path = temp_db("schema_foreign");
  {
    Database db(path, Database::Mode::kReadWriteCreate);
    db.execute("CREATE TABLE mine (x INTEGER)");
  }
  EXPECT_THROW(open_results_database(path), InputError);
  EXPECT_THROW(open_results_database_readonly(temp_db("schema_missing")), InputError);
}

}  // namespace
}  // namespace ctrlsweep::storage
