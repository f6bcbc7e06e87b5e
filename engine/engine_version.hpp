#pragma once
// The engine's numerical version. It enters every sweep point's stable key, so results
// computed by engines that may differ numerically are never mixed: bump it whenever a
// change can alter any stored metric (a solver default, a metric definition, a design).
// 2: transient step metrics by partial fractions on a mode-adaptive grid; exact
//    frequency metrics; undershoot below 1e-9 of the final value counts as none.
// 3: bandwidth at exactly -3 dB below the DC gain (MATLAB's definition), not at half
//    power (-3.0103 dB).

#include <string_view>

namespace ctrlsweep {

inline constexpr std::string_view kEngineVersion = "3";

}  // namespace ctrlsweep
