// `ctrlsweep query` runs user SQL read-only: reads work, every kind of write is refused
// with a message naming it, and the file is unchanged afterwards.
#include "storage/read_only_query.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "storage/schema.hpp"

namespace ctrlsweep::storage {
namespace {

class CollectingSink final : public RowSink {
 public:
  void begin(const std::vector<std::string>& c) override { columns = c; }
  void row(const std::vector<QueryCell>& cells) override { rows.push_back(cells); }
  void end() override {}
  std::vector<std::string> columns;
  std::vector<std::vector<QueryCell>> rows;
};

class ReadOnlyQuery : public ::testing::Test {
 protected:
  void SetUp() override {
    // One file per test: ctest runs the tests of this file in parallel processes.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    path_ = (std::filesystem::temp_directory_path() / ("ctrlsweep_test_query_" + test + ".db")).string();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + ext);
    Database db = open_results_database(path_);
    db.execute("INSERT INTO sweeps (name, scenario, family, description, spec_path, spec_text, spec_hash, base_params, "
               "grid, engine_version, total_points, host, threads, created_at, status) VALUES ('s', 'transient', "
               "'transient', '', '', '', 'h', '{}', '{}', '1', 1, 'h', 1, 'now', 'finished')");
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  std::string contents() const {
    std::ifstream f(path_, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
  }
  std::string refusal(const std::string& sql) {
    Database db = open_results_database_readonly(path_);
    CollectingSink sink;
    try {
      run_read_only_query(db, sql, sink);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(accepted)";
  }
  std::string path_;
};

TEST_F(ReadOnlyQuery, ReadsWork) {
  Database db = open_results_database_readonly(path_);
  CollectingSink sink;
  run_read_only_query(db, "SELECT name, total_points, 1.5 AS x, NULL AS n FROM sweeps; ", sink);
  ASSERT_EQ(sink.rows.size(), 1u);
  EXPECT_EQ(sink.columns, (std::vector<std::string>{"name", "total_points", "x", "n"}));
  EXPECT_EQ(std::get<std::string>(sink.rows[0][0]), "s");
  EXPECT_EQ(std::get<std::int64_t>(sink.rows[0][1]), 1);
  EXPECT_EQ(std::get<double>(sink.rows[0][2]), 1.5);
  EXPECT_TRUE(std::holds_alternative<std::monostate>(sink.rows[0][3]));
  CollectingSink schema;
  run_read_only_query(db, "PRAGMA table_info(sweeps)", schema);
  EXPECT_GT(schema.rows.size(), 10u);
  CollectingSink cte;
  run_read_only_query(db, "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 5) "
                          "SELECT sum(i) FROM n", cte);
  EXPECT_EQ(std::get<std::int64_t>(cte.rows[0][0]), 15);
}

TEST_F(ReadOnlyQuery, WritesAreRefusedWithAClearMessage) {
  const std::string before = contents();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"DELETE FROM sweeps", "refusing DELETE (sweeps)"},
      {"DROP TABLE points", "refusing DROP"},
      {"DROP VIEW v_transient", "refusing DROP"},
      {"UPDATE sweeps SET name = 'x'", "refusing UPDATE (sweeps)"},
      {"INSERT INTO sweeps (name) VALUES ('x')", "refusing INSERT (sweeps)"},
      {"ATTACH DATABASE '/tmp/ctrlsweep_test_other.db' AS other", "refusing ATTACH"},
      {"PRAGMA journal_mode = DELETE", "refusing PRAGMA journal_mode = DELETE (a pragma that writes)"},
      {"PRAGMA user_version = 7", "refusing PRAGMA user_version = 7"},
      {"CREATE TABLE t (x)", "refusing CREATE"},
      {"SELECT 1; DELETE FROM results_transient", "refusing DELETE (results_transient)"},
      {"DELETE FROM points", "cannot modify points because it is a view"},
      {"VACUUM", "query is read-only"},
      {"BEGIN IMMEDIATE", "refusing a transaction statement"},
  };
  for (const auto& [sql, expected] : cases) {
    const std::string message = refusal(sql);
    EXPECT_NE(message.find(expected), std::string::npos) << sql << " -> " << message;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/ctrlsweep_test_other.db"));
  EXPECT_EQ(contents(), before);
  const std::string bad = refusal("SELEKT 1");
  EXPECT_NE(bad.find("SQL error"), std::string::npos) << bad;
}

// Functions are allow-listed: fts3_tokenizer() leaked a library address and, given one,
// crashed the process; load_extension() would run code.
TEST_F(ReadOnlyQuery, OnlyAllowListedFunctionsRun) {
  for (const char* sql : {"SELECT hex(fts3_tokenizer('simple'))",
                          "SELECT fts3_tokenizer('simple', x'4141414141414141')",
                          "SELECT load_extension('libc.so.6')", "SELECT name FROM sweeps WHERE sqlite_offset(name) > 0",
                          "SELECT readfile('/etc/passwd')"}) {
    const std::string message = refusal(sql);
    const bool refused = message.find("refusing the function") != std::string::npos ||
                         message.find("no such function") != std::string::npos;
    EXPECT_TRUE(refused) << sql << " -> " << message;
  }
  EXPECT_EQ(refusal("SELECT round(sqrt(2.0), 3), json_extract('{\"a\": 1}', '$.a'), upper(name), "
                    "row_number() OVER () FROM sweeps"),
            "(accepted)");
  const auto names = allowed_query_functions();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  EXPECT_EQ(std::count(names.begin(), names.end(), "fts3_tokenizer"), 0);
}

TEST_F(ReadOnlyQuery, TableValuedFunctionsAndPragmaFunctionsAreReads) {
  Database db = open_results_database_readonly(path_);
  CollectingSink sink;
  run_read_only_query(db, "SELECT value FROM json_each('[1, 2, 3]')", sink);
  EXPECT_EQ(sink.rows.size(), 3u);
  CollectingSink pragma;
  run_read_only_query(db, "SELECT name FROM pragma_table_info('sweeps') WHERE name = 'spec_hash'", pragma);
  EXPECT_EQ(pragma.rows.size(), 1u);
}

// "SELECT 1; DELETE ..." printed the first result before refusing the second.
TEST_F(ReadOnlyQuery, EveryStatementIsCheckedBeforeTheFirstRuns) {
  Database db = open_results_database_readonly(path_);
  CollectingSink sink;
  EXPECT_THROW(run_read_only_query(db, "SELECT 1; DELETE FROM sweeps", sink), InputError);
  EXPECT_TRUE(sink.columns.empty());
  EXPECT_TRUE(sink.rows.empty());
}

TEST_F(ReadOnlyQuery, BlobsArriveAsLiteralsAndLimitsStopAQuery) {
  Database db = open_results_database_readonly(path_);
  CollectingSink sink;
  run_read_only_query(db, "SELECT x'00ff'", sink);
  EXPECT_EQ(std::get<std::string>(sink.rows.at(0).at(0)), "X'00FF'");
  QueryLimits time;
  time.seconds = 0.2;
  const std::string endless = "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n) SELECT count(*) FROM n";
  try {
    run_read_only_query(db, endless, sink, time);
    FAIL() << "an endless query was not stopped";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("time limit"), std::string::npos) << e.what();
  }
  QueryLimits memory;
  memory.memory_bytes = 16 << 20;
  EXPECT_THROW(run_read_only_query(db, "SELECT length(group_concat(randomblob(1000))) FROM (WITH RECURSIVE n(i) AS "
                                       "(SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 100000) SELECT i FROM n)",
                                   sink, memory),
               InputError);
  // The limits end with the query.
  run_read_only_query(db, "SELECT length(randomblob(50000000))", sink);
}

}  // namespace
}  // namespace ctrlsweep::storage
