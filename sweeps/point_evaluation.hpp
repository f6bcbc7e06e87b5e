#pragma once
// evaluate_grid_point(): one point of a sweep, evaluated into what the results file
// stores, every failure turned into a recorded status ("invalid" for a parameter set
// the scenario refuses, "error" for anything else). The one place a point is evaluated,
// whether by a thread of a plain run or by an MPI worker rank. A point cut short by a
// stop request comes back with status "interrupted" (the caller must not store it).

#include <atomic>
#include <cstdint>

#include "storage/result_writer.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

storage::StoredPoint evaluate_grid_point(const SweepSpec& spec, const PointGrid& grid, std::int64_t index,
                                         ScenarioWorkspace& workspace, const std::atomic<bool>* cancel);

}  // namespace ctrlsweep
