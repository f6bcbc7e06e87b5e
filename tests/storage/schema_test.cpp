// The results database: STRICT tables, WAL, user_version migrations, the public
// views with the columns the spec names.
#include "storage/schema.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"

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
  // 64 KiB pages, a checkpoint every 4 MiB of WAL (not SQLite's default 1000 pages = 64 MB).
  EXPECT_EQ(db.scalar_int("PRAGMA page_size"), 65536);
  EXPECT_EQ(db.scalar_int("PRAGMA wal_autocheckpoint"), 64);
  Statement tables = db.prepare("SELECT name, strict FROM pragma_table_list WHERE schema = 'main' AND type = 'table' "
                                "AND name NOT LIKE 'sqlite_%'");
  int count = 0;
  while (tables.step()) {
    EXPECT_EQ(tables.column_int(1), 1) << tables.column_text(0) << " is not STRICT";
    ++count;
  }
  EXPECT_EQ(count, 5);  // sweeps, traces, three results tables (points is a view)
  // One B-tree per stored point: the results tables are rowid tables (rowid = sweep_id *
  // 2^32 + point_index) with no index of any kind and no foreign key.
  for (const char* table : {"results_disturbance", "results_transient", "results_pendubot"}) {
    EXPECT_EQ(db.scalar_int(fmt::format("SELECT wr FROM pragma_table_list WHERE name = '{}'", table)), 0) << table;
    EXPECT_EQ(db.scalar_int(fmt::format("SELECT count(*) FROM pragma_foreign_key_list('{}')", table)), 0) << table;
    EXPECT_EQ(db.scalar_int(fmt::format("SELECT count(*) FROM pragma_index_list('{}')", table)), 0) << table;
  }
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
    EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sqlite_schema WHERE type = 'view'"), 5);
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

TEST(Schema, VersionTwoFileKeepsEveryPointThroughTheOneRowMigration) {
  // A file written by the two-table layout (points + results): every point, result and
  // trace sample must read back the same through the public views after migrating.
  const std::string path = temp_db("schema_v2_rows");
  std::vector<std::vector<std::string>> before;
  const std::string select =
      "SELECT sweep, point_key, design, overshoot_pct, rise_time, status, message, steps, point_index "
      "FROM v_transient ORDER BY point_index";
  const auto rows_of = [&](const Database& db) {
    std::vector<std::vector<std::string>> rows;
    Statement q = db.prepare(select);
    while (q.step()) {
      std::vector<std::string> row;
      for (int c = 0; c < 9; ++c) row.push_back(q.is_null(c) ? "NULL" : q.column_text(c));
      rows.push_back(row);
    }
    return rows;
  };
  {
    Database db(path, Database::Mode::kReadWriteCreate);
    migrate(db, 2);
    db.execute("INSERT INTO sweeps (id, name, scenario, family, description, spec_path, spec_text, spec_hash, "
               "base_params, grid, engine_version, total_points, host, threads, created_at, status) VALUES (7, "
               "'old', 'transient', 'transient', '', '', '', 'h', '{}', '{}', '1', 3, 'h', 1, 'now', 'incomplete')");
    for (int i = 0; i < 2; ++i) {
      db.execute(fmt::format("INSERT INTO points VALUES (7, {0}, 'key{0}', 'cra', '{{\"k\":{0}}}')", i));
      db.execute(fmt::format("INSERT INTO results_transient (sweep_id, point_index, status, message, steps, "
                             "rhs_evaluations, wall_seconds, design, overshoot_pct, rise_time) VALUES (7, {0}, "
                             "'{1}', {2}, 0, 0, 0.5, 'cra', {3}, 1.25)",
                             i, i == 0 ? "ok" : "unstable", i == 0 ? "NULL" : "'pole at 1'", 4.5 + i));
    }
    db.execute("INSERT INTO traces VALUES (7, 0, 'y', 0, 0.0, 0.0), (7, 0, 'y', 1, 0.1, 0.25)");
    before = rows_of(db);
    ASSERT_EQ(before.size(), 2u);
  }
  Database db = open_results_database(path);
  EXPECT_EQ(db.scalar_int("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(rows_of(db), before);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM points WHERE sweep_id = 7"), 2);
  EXPECT_EQ(db.scalar_text("SELECT parameters FROM v_points WHERE point_index = 1").value_or(""), "{\"k\":1}");
  // Where a point was computed was not recorded before version 5: NULL, not a guess.
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_points WHERE host IS NULL AND rank IS NULL"), 2);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM traces WHERE sweep_id = 7 AND point_index = 0"), 2);
  // Resumable: a point already there is not written twice, a new one is.
  EXPECT_EQ(db.scalar_int("SELECT row_id FROM results_transient WHERE point_index = 1"), point_row_id(7, 1));
  const auto insert = [&](int index) {
    db.execute(fmt::format("INSERT INTO results_transient (row_id, sweep_id, point_index, point_key, point_method, "
                           "params, status, steps, rhs_evaluations, wall_seconds) VALUES ({}, 7, {}, 'k', 'cra', "
                           "'{{}}', 'ok', 0, 0, 0)",
                           point_row_id(7, index), index));
  };
  EXPECT_THROW(insert(0), StorageError);  // already stored
  insert(2);
  // A row whose rowid does not match its (sweep_id, point_index) is refused.
  EXPECT_THROW(db.execute("INSERT INTO results_transient (row_id, sweep_id, point_index, point_key, point_method, "
                          "params, status, steps, rhs_evaluations, wall_seconds) VALUES (5, 7, 3, 'k', 'cra', '{}', "
                          "'ok', 0, 0, 0)"),
               StorageError);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM v_transient"), 3);
}

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(Schema, ForeignFilesAreRefusedAndLeftByteForByteAsTheyWere) {
  const std::string path = temp_db("schema_foreign");
  {
    Database db(path, Database::Mode::kReadWriteCreate);
    db.execute("CREATE TABLE mine (x INTEGER); INSERT INTO mine VALUES (1)");
  }
  const std::string before = bytes_of(path);
  EXPECT_THROW(open_results_database(path), InputError);
  EXPECT_EQ(bytes_of(path), before);  // journal_mode used to be switched to WAL first
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  EXPECT_THROW(open_results_database_readonly(temp_db("schema_missing")), InputError);

  const std::string text = temp_db("schema_text");
  std::ofstream(text) << "sweep,k\nx,1\n";
  EXPECT_THROW(open_results_database(text), InputError);
  EXPECT_EQ(bytes_of(text), "sweep,k\nx,1\n");
  EXPECT_THROW(open_results_database(std::filesystem::temp_directory_path().string()), InputError);
}

TEST(Schema, NewerFilesAreRefusedUnchanged) {
  const std::string path = temp_db("schema_newer");
  { Database db = open_results_database(path); }
  {
    Database db(path, Database::Mode::kReadWrite);
    db.execute("PRAGMA journal_mode = DELETE; PRAGMA user_version = 99");
  }
  const std::string before = bytes_of(path);
  EXPECT_THROW(open_results_database(path), InputError);
  EXPECT_EQ(bytes_of(path), before);
}

// A view or trigger in a file would run inside report, merge and status: only the schema
// ctrlsweep itself creates is accepted.
TEST(Schema, FilesWithObjectsCtrlsweepDoesNotCreateAreRefused) {
  for (const char* extra : {"CREATE VIEW v_more AS SELECT 1",
                            "CREATE TRIGGER t AFTER INSERT ON sweeps BEGIN SELECT 1; END",
                            "CREATE INDEX sweeps_by_host ON sweeps (host)"}) {
    const std::string path = temp_db("schema_extra");
    { Database db = open_results_database(path); }
    {
      Database db(path, Database::Mode::kReadWrite);
      db.execute(extra);
    }
    EXPECT_THROW(open_results_database_readonly(path), InputError) << extra;
    EXPECT_THROW(open_results_database(path), InputError) << extra;
  }
  // A changed definition of one of ctrlsweep's own views is refused too.
  const std::string path = temp_db("schema_changed_view");
  { Database db = open_results_database(path); }
  {
    Database db(path, Database::Mode::kReadWrite);
    db.execute("DROP VIEW v_points; CREATE VIEW v_points AS SELECT 1 AS sweep");
  }
  EXPECT_THROW(open_results_database_readonly(path), InputError);
}

// Two first runs into one new file: schema creation waits for the other run's write
// transaction instead of failing with "table sweeps already exists" or "locked".
TEST(Schema, ConcurrentFirstOpensOfANewFileBothSucceed) {
  for (int trial = 0; trial < 20; ++trial) {
    const std::string path = temp_db("schema_race");
    std::atomic<int> ready{0}, failures{0};
    std::string message;
    std::mutex mutex;
    auto open = [&] {
      ++ready;
      while (ready.load() < 2) {
      }
      try {
        Database db = open_results_database(path);
      } catch (const std::exception& e) {
        ++failures;
        const std::lock_guard<std::mutex> lock(mutex);
        message = e.what();
      }
    };
    std::thread a(open), b(open);
    a.join();
    b.join();
    ASSERT_EQ(failures.load(), 0) << "trial " << trial << ": " << message;
    Database db = open_results_database_readonly(path);
    EXPECT_EQ(db.scalar_int("PRAGMA user_version"), kSchemaVersion);
  }
}

// Readers work on a file they can only read, in a directory they cannot write: here the
// -shm SQLite would create beside the file is blocked by a directory of that name, the
// same failure a read-only directory gives (and one a test run as root can produce).
TEST(Schema, ReadersOpenAFileWhoseSharedMemoryFileCannotBeCreated) {
  const std::string path = temp_db("schema_readonly_dir");
  { Database db = open_results_database(path); }
  std::filesystem::create_directory(path + "-shm");
  Database db = open_results_database_readonly(path);
  EXPECT_EQ(db.scalar_int("SELECT count(*) FROM sweeps"), 0);
  std::filesystem::remove(path + "-shm");
}

// The README's statements about the database hold for the schema this build writes: the
// schema version it names, and every column it lists for each view (v_disturbance and
// v_points completely; v_transient and v_pendubot, whose lists elide with "...", each
// named column, and the loop metrics where it says so).
TEST(Schema, TheReadmeDescribesTheSchemaThisBuildWrites) {
  std::ifstream in(std::string(CTRLSWEEP_SOURCE_DIR) + "/README.md");
  const std::string readme((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(readme.empty());
  EXPECT_NE(readme.find(fmt::format("Tables (schema version {})", kSchemaVersion)), std::string::npos);
  const std::string path = temp_db("schema_readme");
  const Database db = open_results_database(path);
  const std::vector<std::string> loop_metrics = {"gain_margin_db", "phase_margin_deg", "gain_crossover_frequency",
                                                 "phase_crossover_frequency", "delay_margin", "sensitivity_peak",
                                                 "complementary_sensitivity_peak"};
  for (const char* view : {"v_disturbance", "v_transient", "v_pendubot", "v_points"}) {
    SCOPED_TRACE(view);
    const std::string row_start = std::string("| `") + view + "` | ";
    const std::size_t at = readme.find(row_start);
    ASSERT_NE(at, std::string::npos);
    const std::string row = readme.substr(at + row_start.size(), readme.find('\n', at) - at - row_start.size());
    // The listed names: words of the row outside parentheses, split at commas.
    std::vector<std::string> listed;
    std::string clean;
    int depth = 0;
    for (const char c : row) {
      if (c == '(') ++depth;
      else if (c == ')') --depth;
      else if (depth == 0) clean += c;
    }
    std::size_t from = 0;
    while (from < clean.size()) {
      const std::size_t comma = std::min(clean.find(',', from), clean.size());
      std::string item = clean.substr(from, comma - from);
      item.erase(0, item.find_first_not_of(" `"));
      item.erase(item.find_last_not_of(" `|") + 1);
      if (!item.empty() && item.find(' ') == std::string::npos && item != "\u2026" && item != "…") listed.push_back(item);
      from = comma + 1;
    }
    const std::vector<std::string> actual = columns_of(db, view);
    for (const std::string& name : listed) {
      EXPECT_NE(std::find(actual.begin(), actual.end(), name), actual.end()) << name << " is not a column of " << view;
    }
    if (row.find("the loop metrics") != std::string::npos) {
      for (const std::string& name : loop_metrics) {
        EXPECT_NE(std::find(actual.begin(), actual.end(), name), actual.end()) << name;
      }
    }
    if (row.find("…") == std::string::npos) {  // a complete list: every column named
      for (const std::string& name : actual) {
        const bool named = std::find(listed.begin(), listed.end(), name) != listed.end() ||
                           std::find(loop_metrics.begin(), loop_metrics.end(), name) != loop_metrics.end() ||
                           row.find(name) != std::string::npos;
        EXPECT_TRUE(named) << view << "." << name << " is not in the README";
      }
    }
  }
}

}  // namespace
}  // namespace ctrlsweep::storage
