#include "sweeps/pending_points.hpp"

#include <algorithm>

#include "storage/sweep_store.hpp"

namespace ctrlsweep {

PendingPoints::PendingPoints(const storage::Database* reader, PendingPointsOptions options)
    : reader_(reader), options_(options) {}

void PendingPoints::load_slab_locked(std::int64_t first_slot) {
  slab_begin_ = first_slot;
  slab_end_ = std::min(options_.shard_slots, first_slot + kSlab);
  stored_.assign(static_cast<std::size_t>(slab_end_ - slab_begin_), false);
  if (reader_ == nullptr || slab_end_ <= slab_begin_) return;
  const std::int64_t shard = options_.shard, count = options_.shard_count;
  for (const std::int64_t index : storage::stored_point_indices(*reader_, options_.sweep_id, slab_begin_ * count + shard,
                                                                (slab_end_ - 1) * count + shard, shard, count)) {
    stored_[static_cast<std::size_t>((index - shard) / count - slab_begin_)] = true;
  }
}

bool PendingPoints::advance_locked() {
  for (;;) {
    if (cursor_ >= options_.shard_slots) return false;
    if (cursor_ < slab_begin_ || cursor_ >= slab_end_) load_slab_locked(cursor_);
    const auto in_slab = static_cast<std::size_t>(cursor_ - slab_begin_);
    const auto next = std::find(stored_.begin() + static_cast<std::ptrdiff_t>(in_slab), stored_.end(), false);
    cursor_ = slab_begin_ + (next - stored_.begin());
    if (cursor_ < slab_end_) return true;
  }
}

std::int64_t PendingPoints::take(std::int64_t count, std::vector<std::int64_t>& out, std::int64_t end_before) {
  std::lock_guard lock(mutex_);
  std::int64_t taken = 0;
  while (taken < count && advance_locked()) {
    const std::int64_t index = cursor_ * options_.shard_count + options_.shard;
    if (index >= end_before) break;
    out.push_back(index);
    ++cursor_;
    ++taken;
  }
  handed_out_ += taken;
  return taken;
}

std::optional<std::int64_t> PendingPoints::peek() {
  std::lock_guard lock(mutex_);
  if (!advance_locked()) return std::nullopt;
  return cursor_ * options_.shard_count + options_.shard;
}

std::int64_t PendingPoints::remaining() const {
  std::lock_guard lock(mutex_);
  return std::max<std::int64_t>(0, options_.pending - handed_out_);
}

}  // namespace ctrlsweep
