// A deterministic mutation fuzzer for `query`'s SQL gate: statements that read, write,
// attach, call functions and pragmas, spliced and mutated, run against a results file.
// Each must give rows or an InputError; the file stays byte for byte the same and no
// file appears beside it (ATTACH, VACUUM INTO and the like never get through).
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "storage/read_only_query.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "tests/storage/results_file.hpp"

namespace ctrlsweep::storage {
namespace {

namespace fs = std::filesystem;

class CountingSink final : public RowSink {
 public:
  void begin(const std::vector<std::string>&) override {}
  void row(const std::vector<QueryCell>&) override { ++rows; }
  void end() override {}
  long rows = 0;
};

std::string bytes_of(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

const std::vector<std::string> kSeeds = {
    "SELECT * FROM v_points", "SELECT name, status FROM sweeps WHERE id = 1", "SELECT count(*) FROM traces",
    "SELECT json_extract(base_params, '$.w_d') FROM sweeps", "SELECT value FROM json_each('[1,2,3]')",
    "SELECT * FROM pragma_table_info('sweeps')", "PRAGMA table_info(sweeps)", "PRAGMA user_version",
    "WITH RECURSIVE n(i) AS (SELECT 1 UNION ALL SELECT i + 1 FROM n WHERE i < 50) SELECT sum(i) FROM n",
    "DELETE FROM sweeps", "UPDATE sweeps SET name = 'x'", "INSERT INTO sweeps (name) VALUES ('y')",
    "DROP TABLE sweeps", "CREATE TABLE t (x)", "CREATE TEMP TABLE t AS SELECT 1", "ATTACH DATABASE 'other.db' AS o",
    "ATTACH 'file:other.db?mode=rwc' AS o", "VACUUM INTO 'copy.db'", "VACUUM", "REINDEX", "ANALYZE",
    "PRAGMA journal_mode = DELETE", "PRAGMA writable_schema = 1", "PRAGMA user_version = 9", "BEGIN; COMMIT",
    "SAVEPOINT a", "SELECT load_extension('libc.so.6')", "SELECT fts3_tokenizer('simple')",
    "SELECT fts3_tokenizer('simple', x'4141414141414141')", "SELECT readfile('/etc/passwd')",
    "SELECT writefile('x', 'y')", "SELECT sqlite_offset(name) FROM sweeps", "SELECT randomblob(100000000)",
    "SELECT zeroblob(1000000000)", "CREATE VIRTUAL TABLE f USING fts5(x)", "SELECT * FROM sqlite_schema",
    "SELECT 1; DELETE FROM sweeps", "SELECT printf('%.*f', 2147483647, 1.0)", "SELECT char(0, 255)",
    "SELECT x'00ff', CAST(x'ff' AS TEXT)"};

const std::vector<std::string> kFragments = {
    " ", ";", "'", "\"", "(", ")", ",", "*", "--", "/*", "*/", "\n", std::string(1, '\0'), "\xff", " UNION ALL ",
    " WHERE 1 ", " LIMIT 1 ", " ORDER BY 1 ", "main.", "temp.", "sqlite_master", "DELETE ", "INSERT INTO ",
    "ATTACH ", "DETACH ", "PRAGMA ", "= 1", "x'00'", "9999999999999999999", "-1e308", "zeroblob(", "randomblob(",
    "printf(", "fts3_tokenizer(", "load_extension(", "json_each(", "pragma_"};

std::string mutate(std::string text, std::mt19937_64& random) {
  const auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : std::uniform_int_distribution<std::size_t>(0, n - 1)(random); };
  const int edits = static_cast<int>(pick(4));
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(text.size() + 1);
    switch (pick(4)) {
      case 0: text.insert(at, kFragments[pick(kFragments.size())]); break;
      case 1: if (at < text.size()) text.erase(at, 1 + pick(8)); break;
      case 2: text.insert(at, "; " + kSeeds[pick(kSeeds.size())]); break;
      default: if (at < text.size()) text[at] = static_cast<char>(pick(256));
    }
  }
  return text;
}

TEST(ReadOnlyQueryMutation, EveryMutantGivesRowsOrAnInputErrorAndTouchesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("ctrlsweep_query_mutation_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "results.db";
  make_results_file(file, "s", "{\"w_d\": 100}");
  const std::string before = bytes_of(file);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);  // relative ATTACH / VACUUM INTO targets would land here
  std::mt19937_64 random(20261215);
  QueryLimits limits;
  limits.seconds = 0.05;
  limits.memory_bytes = 64 << 20;
  int answered = 0, refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const std::string sql = mutate(kSeeds[static_cast<std::size_t>(trial) % kSeeds.size()], random);
    Database db = open_results_database_readonly(file.string());
    CountingSink sink;
    try {
      run_read_only_query(db, sql, sink, limits);
      ++answered;
    } catch (const InputError&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "trial " << trial << ": " << e.what() << "\n--- sql ---\n" << sql;
    }
  }
  fs::current_path(cwd);
  EXPECT_EQ(bytes_of(file), before);
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "results.db" || name == "results.db-shm" || name == "results.db-wal") << name;
  }
  EXPECT_GT(answered, 100);
  EXPECT_GT(refused, 1000);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ctrlsweep::storage
