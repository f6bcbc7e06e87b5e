#pragma once
// Merging results databases (shards of one sweep run by separate processes or machines,
// or unrelated sweeps) into one. Sweeps are matched by name; a sweep present on both
// sides must have the same spec hash and engine version (else InputError, and the
// output is left as it was). Points already in the output are kept, never replaced, so
// merging is idempotent and shards may overlap.

#include <string>
#include <vector>

#include "storage/database.hpp"

namespace ctrlsweep::storage {

struct MergeSummary {
  int sweeps_created = 0;
  long long points_added = 0;
  long long points_already_present = 0;
};

// Each shard in its own transaction: a failure leaves the earlier shards merged.
MergeSummary merge_databases(Database& out, const std::vector<std::string>& shard_paths);

}  // namespace ctrlsweep::storage
