#pragma once
// Stored points as a sweep makes them, for the storage and message benchmarks: one point
// of the family evaluated once and copied `count` times with their own index.
#include <string>
#include <vector>

#include "engine/catalog/scenario_catalog.hpp"
#include "storage/result_writer.hpp"

namespace ctrlsweep {

// `scenario` at its defaults with the parameters `overrides` (name, value text).
inline std::vector<storage::StoredPoint> sample_points(
    const std::string& scenario_name, int count, const std::vector<std::pair<std::string, std::string>>& overrides,
    const std::string& method, const std::string& params_json) {
  const Scenario& scenario = find_scenario(scenario_name);
  const auto workspace = scenario.make_workspace();
  ParameterSet values = scenario.schema().defaults();
  for (const auto& [name, value] : overrides) values.assign(scenario.schema().parse(name, value, scenario_name));
  const PointOutcome outcome = scenario.evaluate(values, *workspace, {});
  std::vector<storage::StoredPoint> points(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    storage::StoredPoint& p = points[static_cast<std::size_t>(i)];
    p.index = i;
    p.key = "0123456789abcdef0123456789abcdef";
    p.method = method;
    p.params_json = params_json;
    p.outcome = outcome;
  }
  return points;
}

// The widest rows a fast sweep produces: a sixth-order CRA design.
inline std::vector<storage::StoredPoint> transient_sample_points(int count) {
  return sample_points("transient", count, {{"order", "6"}}, "cra",
                       R"({"design":"cra","order":6,"alpha":2.3454545454545452,"tau":0.42813323987193935,"k":1.05})");
}

}  // namespace ctrlsweep
