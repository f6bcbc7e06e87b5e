#pragma once
// The rule for a sweep's name, the one a spec must follow and the one every name read
// back from a results file (a shard to merge, a file to report on) is held to: names
// become file names, HTML anchors and figure titles, so a crafted file must not be able
// to bring in a path, markup or a line break through one.

#include <string>
#include <string_view>

namespace ctrlsweep::storage {

inline constexpr std::size_t kMaxSweepNameLength = 1000;

// Letters, digits, '-', '_' and '.'; starts with a letter or digit; 1 to
// kMaxSweepNameLength characters.
bool is_valid_sweep_name(std::string_view name);

// The rule in words, for error messages.
std::string sweep_name_rule();

}  // namespace ctrlsweep::storage
