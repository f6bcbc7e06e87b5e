#include "storage/sweep_name.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace ctrlsweep::storage {
namespace {

bool is_ascii_alnum(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'); }

}  // namespace

bool is_valid_sweep_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxSweepNameLength || !is_ascii_alnum(name.front())) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return is_ascii_alnum(c) || c == '-' || c == '_' || c == '.'; });
}

std::string sweep_name_rule() {
  return fmt::format("use letters, digits, '-', '_' and '.' only, starting with a letter or digit, at most {} "
                     "characters",
                     kMaxSweepNameLength);
}

}  // namespace ctrlsweep::storage
