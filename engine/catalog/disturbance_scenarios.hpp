#pragma once
// didf_ex1 and didf_ex2 behind the generic Scenario interface: the schema of
// engine/disturbance/scenarios.hpp, one SUNDIALS SolverWorkspace per thread, and the
// result columns of v_disturbance (the effective design values kp, kq, l, w0 next to the metrics of 4.5).
// Failure words are the RunStatus names (diverged, solver_error, nonfinite,
// unstable_nominal, interrupted).

#include <memory>
#include <vector>

#include "engine/scenario/scenario.hpp"

namespace ctrlsweep::disturbance {

std::vector<std::unique_ptr<Scenario>> make_disturbance_sweep_scenarios();

}  // namespace ctrlsweep::disturbance
