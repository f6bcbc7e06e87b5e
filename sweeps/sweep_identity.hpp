#pragma once
// What identifies a sweep in a database beyond its name: the hash of the grid's meaning
// (scenario, engine version, method values, every base parameter, every axis value and
// the zip structure, all in canonical text, so comments, formatting and spellings such
// as 1 vs 1.0 do not matter), and the JSON stored with it.

#include <string>

#include "storage/sweep_store.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

std::string spec_hash(const SweepSpec& spec);
// Every parameter at its fixed or default value (null for a derived default).
std::string base_params_json(const SweepSpec& spec);
// {"methods": [...], "axes": [{"key": ..., "values": [...]}, ...], "dimensions": [[...]]}
std::string grid_json(const SweepSpec& spec);
// What a results file records of the sweep (name, scenario, spec, hash, grid, engine).
storage::SweepDefinition sweep_definition(const SweepSpec& spec, std::int64_t total_points);

}  // namespace ctrlsweep
