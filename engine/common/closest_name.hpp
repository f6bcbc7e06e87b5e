#pragma once
// did_you_mean(): the known name a mistyped one most likely meant, for error messages
// ("unknown parameter 'kp2' ...; did you mean 'kp'?"). The measure is the optimal string
// alignment distance (Levenshtein plus the swap of two neighbours, the commonest typo),
// and a name is suggested only when it is close: at most one edit for names of up to
// four characters, at most a third of the name otherwise. Case is ignored.

#include <string>
#include <string_view>
#include <vector>

namespace ctrlsweep {

std::size_t edit_distance(std::string_view a, std::string_view b);

// "; did you mean 'NAME'?" for the closest known name, or "" when none is close (or the
// closest two are equally close: no guess is better than a wrong one).
std::string did_you_mean(std::string_view wanted, const std::vector<std::string_view>& known);

// The message for a name that is none of `known` (in their order): "unknown WHAT 'NAME'
// (expected a, b or c); did you mean 'b'?", the suggestion only where one is close.
std::string unknown_name(std::string_view what, std::string_view name, const std::vector<std::string_view>& known);

}  // namespace ctrlsweep
