#pragma once
// Merging results databases (shards of one sweep run by separate processes or machines,
// or unrelated sweeps) into one. Sweeps are matched by name; a sweep present on both
// sides must have the same spec hash and engine version (else InputError, and the
// output is left as it was). Points already in the output are kept, never replaced, so
// merging is idempotent and shards may overlap.

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "storage/database.hpp"

namespace ctrlsweep::storage {

struct MergeSummary {
  int sweeps_created = 0;
  long long points_added = 0;
  long long points_already_present = 0;
};

// A merge stopped by its stop flag: the shard being merged was rolled back, the ones
// before it are merged (`ctrlsweep merge` exits 130; the same command finishes the job).
class MergeInterrupted : public std::runtime_error {
 public:
  explicit MergeInterrupted(const std::string& message) : std::runtime_error(message) {}
};

// Throws InputError when `shard_path` cannot be merged: not a current ctrlsweep results
// file, or a sweep name no spec can give. Reads only; `merge` calls it for every shard
// before it creates or opens the output.
void check_mergeable_shard(const std::string& shard_path);

// Each shard in its own transaction: a failure leaves the earlier shards merged. `stop`
// (may be null) is polled while SQLite works; once true the merge throws
// MergeInterrupted.
MergeSummary merge_databases(Database& out, const std::vector<std::string>& shard_paths,
                             const std::atomic<bool>* stop = nullptr);

}  // namespace ctrlsweep::storage
