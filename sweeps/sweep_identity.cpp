#include "sweeps/sweep_identity.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "engine/scenario/engine_version.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/point_key.hpp"

namespace ctrlsweep {
namespace {

nlohmann::json value_json(const ParameterSchema& schema, const ParameterValue& v) {
  if (schema.specs()[v.index].is_text()) return v.text;
  if (v.canonical.empty()) return nullptr;
  return nlohmann::json::parse(v.canonical);
}

}  // namespace

std::string spec_hash(const SweepSpec& spec) {
  std::string text = fmt::format("spec;engine={};scenario={};base={};methods=", kEngineVersion,
                                 spec.scenario->name(), spec.base.canonical());
  for (const auto& m : spec.methods) text += m.canonical + ",";
  for (const auto& axis : spec.axes) {
    text += ";axis " + axis.key + "=";
    for (const auto& v : axis.values) text += v.canonical + ",";
  }
  for (const auto& d : spec.dimensions) text += fmt::format(";dimension {}", fmt::join(d, ","));
  return stable_hash(text);
}

std::string base_params_json(const SweepSpec& spec) {
  const ParameterSchema& schema = spec.base.schema();
  std::vector<ParameterValue> values;
  for (const auto& p : schema.specs()) {
    ParameterValue v;
    v.index = schema.index_of(p.name);
    if (p.is_text()) v.text = spec.base.choice(p.name);
    else {
      v.number = spec.base.number(p.name);
      if (!std::isnan(v.number)) v.canonical = canonical_number(v.number);
    }
    values.push_back(v);
  }
  std::vector<const ParameterValue*> pointers;
  for (const auto& v : values) pointers.push_back(&v);
  return parameters_json(schema, pointers);
}

std::string grid_json(const SweepSpec& spec) {
  const ParameterSchema& schema = spec.base.schema();
  nlohmann::json j;
  j["method_parameter"] = std::string(spec.scenario->method_parameter());
  j["methods"] = nlohmann::json::array();
  for (const auto& m : spec.methods) j["methods"].push_back(m.text);
  j["axes"] = nlohmann::json::array();
  for (const auto& axis : spec.axes) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& v : axis.values) values.push_back(value_json(schema, v));
    j["axes"].push_back({{"key", axis.key}, {"values", values}});
  }
  j["dimensions"] = nlohmann::json::array();
  for (const auto& d : spec.dimensions) {
    nlohmann::json keys = nlohmann::json::array();
    for (int a : d) keys.push_back(spec.axes[a].key);
    j["dimensions"].push_back(keys);
  }
  return j.dump();
}

storage::SweepDefinition sweep_definition(const SweepSpec& spec, std::int64_t total_points) {
  storage::SweepDefinition definition;
  definition.name = spec.name;
  definition.scenario = std::string(spec.scenario->name());
  definition.family = std::string(to_string(spec.scenario->family()));
  definition.description = spec.description;
  definition.spec_path = spec.path;
  definition.spec_text = spec.text;
  definition.spec_hash = spec_hash(spec);
  definition.base_params = base_params_json(spec);
  definition.grid = grid_json(spec);
  definition.engine_version = std::string(kEngineVersion);
  definition.total_points = total_points;
  return definition;
}

}  // namespace ctrlsweep
