// PendingPoints hands out exactly the shard's indices the file does not hold, in order,
// across slabs, under a method boundary, and to concurrent takers each index once.
#include "sweeps/pending_points.hpp"

#include <algorithm>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "storage/schema.hpp"
#include "tests/storage/results_file.hpp"

namespace ctrlsweep {
namespace {

TEST(PendingPoints, WithoutAFileEveryShardIndexInOrder) {
  PendingPoints pending(nullptr, {.sweep_id = 1, .shard = 1, .shard_count = 3, .shard_slots = 4, .pending = 4});
  std::vector<std::int64_t> out;
  EXPECT_EQ(pending.peek(), 1);
  EXPECT_EQ(pending.take(3, out), 3);
  EXPECT_EQ(pending.remaining(), 1);
  EXPECT_EQ(pending.take(3, out, 10), 0);  // 10 is not below the limit
  EXPECT_EQ(pending.take(3, out), 1);
  EXPECT_EQ(out, (std::vector<std::int64_t>{1, 4, 7, 10}));
  EXPECT_EQ(pending.take(3, out), 0);
  EXPECT_FALSE(pending.peek());
}

TEST(PendingPoints, SkipsStoredPointsAcrossSlabsAndConcurrentTakersShareTheRest) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "ctrlsweep_pending_points.db";
  std::filesystem::remove(file);
  storage::make_results_file(file, "s");
  // Points 0..199,999 of sweep 1, every third one stored (three slabs of 65,536).
  constexpr std::int64_t kSlots = 200'000;
  {
    storage::Database db = storage::open_results_database(file.string());
    db.execute("BEGIN");
    storage::Statement insert = db.prepare(
        "INSERT INTO results_transient (row_id, sweep_id, point_index, point_key, point_method, params, status, steps, "
        "rhs_evaluations, wall_seconds) VALUES (?, 1, ?, 'k', 'm', '{}', 'ok', 0, 0, 0)");
    for (std::int64_t i = 0; i < kSlots; i += 3) {
      insert.bind(1, storage::point_row_id(1, i)).bind(2, i);
      insert.run();
    }
    db.execute("COMMIT");
  }
  const storage::Database reader = storage::open_results_database_readonly(file.string());
  const std::int64_t pending_count = kSlots - (kSlots + 2) / 3;
  PendingPoints pending(&reader, {.sweep_id = 1, .shard = 0, .shard_count = 1, .shard_slots = kSlots,
                                  .pending = pending_count});
  std::vector<std::vector<std::int64_t>> taken(3);
  std::vector<std::thread> threads;
  for (auto& mine : taken) {
    threads.emplace_back([&pending, &mine] {
      while (pending.take(7, mine) > 0) {
      }
    });
  }
  for (auto& t : threads) t.join();
  std::vector<std::int64_t> all;
  for (const auto& mine : taken) {
    EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
    all.insert(all.end(), mine.begin(), mine.end());
  }
  std::sort(all.begin(), all.end());
  std::vector<std::int64_t> expected;
  for (std::int64_t i = 0; i < kSlots; ++i) {
    if (i % 3 != 0) expected.push_back(i);
  }
  EXPECT_EQ(all, expected);
  EXPECT_EQ(pending.remaining(), 0);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace ctrlsweep
