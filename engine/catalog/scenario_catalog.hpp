#pragma once
// The scenario catalog: every scenario a sweep spec or `--scenario` can name (the
// disturbance family's didf_ex1 and didf_ex2, transient, pendubot), behind the one
// Scenario interface of engine/scenario/scenario.hpp.

#include <memory>
#include <string_view>
#include <vector>

#include "engine/scenario/scenario.hpp"

namespace ctrlsweep {

// Every scenario, in a fixed order (an immutable table built on first use).
const std::vector<std::unique_ptr<Scenario>>& scenario_registry();
// Throws InputError naming the known scenarios.
const Scenario& find_scenario(std::string_view name);

}  // namespace ctrlsweep
