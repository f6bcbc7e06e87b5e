#pragma once
// The engine's numerical version. It enters every sweep point's stable key, so results
// computed by engines that may differ numerically are never mixed: bump it whenever a
// change can alter any stored metric (a solver default, a metric definition, a design).

#include <string_view>

namespace ctrlsweep {

inline constexpr std::string_view kEngineVersion = "1";

}  // namespace ctrlsweep
