#pragma once
// Stable 128-bit hashes, written as 32 hex digits: the same text gives the same key on
// every machine, compiler and run (unlike std::hash). Two FNV-1a 64 streams with
// different offset bases, each finished by a MurmurHash3 fmix64 so that nearby texts
// scatter.
//
// point_key = stable_hash("point;engine=<version>;scenario=<name>;<canonical parameters>")
// where the canonical parameters are ParameterSet::canonical(): every parameter of the
// scenario (the method and the solver settings included) in name order.

#include <string>
#include <string_view>

#include "engine/scenario/parameter_schema.hpp"

namespace ctrlsweep {

std::string stable_hash(std::string_view text);

std::string point_key(std::string_view scenario, const ParameterSet& values);

}  // namespace ctrlsweep
