// merge_databases(): shards are attached by an encoded read-only URI, so the file merged
// is the one named, whatever characters its path holds, and the shard is not written.
#include "storage/merge.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "tests/storage/results_file.hpp"

namespace ctrlsweep::storage {
namespace {

namespace fs = std::filesystem;

fs::path fresh_directory(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string bytes_of(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(Merge, ShardPathsWithUriCharactersMergeThatVeryFile) {
  const fs::path dir = fresh_directory("ctrlsweep_test_merge_uri");
  // Decoy files that an unencoded "file:" URI would have opened instead.
  make_results_file(dir / "xA.db", "decoy-a");
  make_results_file(dir / "y", "decoy-y");
  make_results_file(dir / "x%41.db", "percent");
  make_results_file(dir / "y#z.db", "hash");
  const std::string before = bytes_of(dir / "x%41.db");
  Database out = open_results_database((dir / "out.db").string());
  const MergeSummary s = merge_databases(out, {(dir / "x%41.db").string(), (dir / "y#z.db").string()});
  EXPECT_EQ(s.sweeps_created, 2);
  EXPECT_EQ(out.scalar_int("SELECT count(*) FROM sweeps WHERE name IN ('percent', 'hash')"), 2);
  EXPECT_EQ(out.scalar_int("SELECT count(*) FROM sweeps WHERE name LIKE 'decoy%'"), 0);
  EXPECT_EQ(bytes_of(dir / "x%41.db"), before);
  fs::remove_all(dir);
}

TEST(Merge, AShardWithAViewOfItsOwnIsRefusedBeforeAnythingIsCopied) {
  const fs::path dir = fresh_directory("ctrlsweep_test_merge_view");
  make_results_file(dir / "shard.db", "crafted");
  {
    Database db((dir / "shard.db").string(), Database::Mode::kReadWrite);
    db.execute("CREATE VIEW v_extra AS SELECT 1");
  }
  Database out = open_results_database((dir / "out.db").string());
  try {
    (void)merge_databases(out, {(dir / "shard.db").string()});
    FAIL() << "a shard with a foreign view was merged";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("view 'v_extra'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(out.scalar_int("SELECT count(*) FROM sweeps"), 0);
  fs::remove_all(dir);
}

// A sweep name no spec can give (it would become a gnuplot command line or a path
// wherever the merged file is reported on) is refused before the output is touched.
TEST(Merge, AShardWithACraftedSweepNameIsRefusedBeforeTheOutputIsOpened) {
  const fs::path dir = fresh_directory("ctrlsweep_test_merge_name");
  make_results_file(dir / "shard.db", "fine");
  {
    Database db((dir / "shard.db").string(), Database::Mode::kReadWrite);
    db.execute("UPDATE sweeps SET name = 'a' || char(10) || 'system(\"id\")'");
  }
  try {
    check_mergeable_shard((dir / "shard.db").string());
    FAIL() << "a crafted name was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("which no spec can give"), std::string::npos) << e.what();
  }
  Database out = open_results_database((dir / "out.db").string());
  EXPECT_THROW(merge_databases(out, {(dir / "shard.db").string()}), InputError);
  EXPECT_EQ(out.scalar_int("SELECT count(*) FROM sweeps"), 0);
  fs::remove_all(dir);
}

TEST(Merge, AStopRequestEndsTheMergeWithNothingHalfCopied) {
  const fs::path dir = fresh_directory("ctrlsweep_test_merge_stop");
  make_results_file(dir / "a.db", "a");
  make_results_file(dir / "b.db", "b");
  Database out = open_results_database((dir / "out.db").string());
  const std::atomic<bool> stop{true};
  EXPECT_THROW(merge_databases(out, {(dir / "a.db").string(), (dir / "b.db").string()}, &stop), MergeInterrupted);
  EXPECT_EQ(out.scalar_int("SELECT count(*) FROM sweeps"), 0);
  const std::atomic<bool> go{false};
  EXPECT_EQ(merge_databases(out, {(dir / "a.db").string(), (dir / "b.db").string()}, &go).sweeps_created, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ctrlsweep::storage
