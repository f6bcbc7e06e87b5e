#pragma once
// PendingPoints: hands out the point indices of a shard that the results file does not
// hold yet, in increasing order, to any number of takers (threads of this process and,
// through the MPI coordinator, other ranks). Which points are stored is read from the
// file one slab of 65,536 shard slots at a time, so memory does not grow with the grid.
//
// Thread-safe: every member may be called from any thread. Not copyable or movable
// (holds a mutex). The reader connection, when given, must outlive the object and is
// used only under its lock.

#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "storage/database.hpp"

namespace ctrlsweep {

struct PendingPointsOptions {
  std::int64_t sweep_id = 0;
  std::int64_t shard = 0;        // the shard's points have index % shard_count == shard
  std::int64_t shard_count = 1;
  std::int64_t shard_slots = 0;  // how many points the shard has
  std::int64_t pending = 0;      // how many of them are not stored (for remaining())
};

class PendingPoints {
 public:
  // `reader` (may be null: nothing is stored) answers which points are stored.
  PendingPoints(const storage::Database* reader, PendingPointsOptions options);
  PendingPoints(const PendingPoints&) = delete;
  PendingPoints& operator=(const PendingPoints&) = delete;

  // Appends up to `count` pending indices below `end_before` to `out` and returns how
  // many; 0 only when no pending index below `end_before` is left.
  std::int64_t take(std::int64_t count, std::vector<std::int64_t>& out,
                    std::int64_t end_before = INT64_MAX);
  // The next index take() would hand out, if any.
  std::optional<std::int64_t> peek();
  // Pending points not handed out yet.
  std::int64_t remaining() const;

 private:
  static constexpr std::int64_t kSlab = 1 << 16;  // shard slots read from the file at a time
  bool advance_locked();  // moves the cursor to the next pending slot; false at the end
  void load_slab_locked(std::int64_t first_slot);

  const storage::Database* reader_;
  PendingPointsOptions options_;
  mutable std::mutex mutex_;
  std::int64_t slab_begin_ = 0, slab_end_ = 0;  // loaded slots [begin, end)
  std::vector<bool> stored_;                    // of the loaded slab
  std::int64_t cursor_ = 0;                     // next slot to look at
  std::int64_t handed_out_ = 0;
};

}  // namespace ctrlsweep
