#include "engine/common/closest_name.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace ctrlsweep {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  const std::size_t n = a.size(), m = b.size();
  // Three rows of the dynamic programme: two back are needed for a transposition.
  std::vector<std::size_t> before(m + 1), previous(m + 1), current(m + 1);
  for (std::size_t j = 0; j <= m; ++j) previous[j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t substitution = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + substitution});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1])) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[m];
}

std::string did_you_mean(std::string_view wanted, const std::vector<std::string_view>& known) {
  const std::size_t allowed = wanted.size() <= 4 ? 1 : wanted.size() / 3;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  std::string_view best_name;
  bool tie = false;
  for (const std::string_view name : known) {
    const std::size_t d = edit_distance(wanted, name);
    if (d < best) {
      best = d;
      best_name = name;
      tie = false;
    } else if (d == best) {
      tie = true;
    }
  }
  if (best == 0 || best > allowed || tie) return "";
  return "; did you mean '" + std::string(best_name) + "'?";
}

std::string unknown_name(std::string_view what, std::string_view name, const std::vector<std::string_view>& known) {
  std::string expected;
  for (std::size_t i = 0; i < known.size(); ++i) {
    expected += (i == 0 ? "" : i + 1 == known.size() ? " or " : ", ") + std::string(known[i]);
  }
  return "unknown " + std::string(what) + " '" + std::string(name) + "' (expected " + expected + ")" +
         did_you_mean(name, known);
}

}  // namespace ctrlsweep
