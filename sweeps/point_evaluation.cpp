#include "sweeps/point_evaluation.hpp"

#include <chrono>
#include <exception>

namespace ctrlsweep {

storage::StoredPoint evaluate_grid_point(const SweepSpec& spec, const PointGrid& grid, std::int64_t index,
                                         ScenarioWorkspace& workspace, const std::atomic<bool>* cancel) {
  const Scenario& scenario = *spec.scenario;
  storage::StoredPoint stored;
  stored.index = index;
  const auto failure = [&](std::string status, std::string message) {
    stored.outcome = PointOutcome{};
    stored.outcome.status = std::move(status);
    stored.outcome.message = std::move(message);
    stored.outcome.cells.assign(scenario.result_columns().size(), std::monostate{});
  };
  auto t0 = std::chrono::steady_clock::now();
  try {
    GridPoint point = grid.point(index);
    t0 = std::chrono::steady_clock::now();  // wall_seconds: the evaluation alone
    stored.key = std::move(point.key);
    stored.method = std::move(point.method);
    stored.params_json = std::move(point.params_json);
    EvaluateOptions options;
    options.keep_trace = spec.traces.keeps(index);
    options.max_trace_samples = spec.traces.max_samples;
    options.cancel = cancel;
    try {
      stored.outcome = scenario.evaluate(point.values, workspace, options);
    } catch (const InputError& e) {
      failure("invalid", e.what());
    } catch (const std::exception& e) {
      failure("error", e.what());
    }
  } catch (const std::exception& e) {  // the grid expansion itself failed: a bug, but the sweep goes on
    failure("error", e.what());
  }
  stored.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stored;
}

}  // namespace ctrlsweep
