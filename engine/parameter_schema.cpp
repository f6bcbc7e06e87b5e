#include "parameter_schema.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "input_error.hpp"

namespace ctrlsweep {

double ParameterSet::number(const std::string& name) const {
  const auto it = numbers_.find(name);
  if (it == numbers_.end()) throw std::logic_error("no numeric parameter " + name);
  return it->second;
}

const std::string& ParameterSet::choice(const std::string& name) const {
  const auto it = choices_.find(name);
  if (it == choices_.end()) throw std::logic_error("no choice parameter " + name);
  return it->second;
}

const ParameterSpec* ParameterSchema::find(const std::string& name) const {
  for (const auto& spec : specs_) if (spec.name == name) return &spec;
  return nullptr;
}

ParameterSet ParameterSchema::resolve(const std::vector<std::pair<std::string, std::string>>& overrides,
                                      const std::string& scenario) const {
  ParameterSet set;
  for (const auto& spec : specs_) {
    if (spec.kind == ParameterSpec::Kind::kChoice) set.choices_[spec.name] = spec.default_text;
    else set.numbers_[spec.name] = spec.default_value;
  }
  for (const auto& [key, text] : overrides) {
    const ParameterSpec* spec = find(key);
    if (spec == nullptr) {
      std::string known;
      for (const auto& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError(fmt::format("unknown parameter '{}' for scenario {} (known: {})", key,
                                   scenario, known));
    }
    set.given_[key] = true;
    if (spec->kind == ParameterSpec::Kind::kChoice) {
      bool ok = false;
      for (const auto& c : spec->choices) ok |= c == text;
      if (!ok) {
        throw InputError(fmt::format("{} = '{}': expected one of {}", key, text,
                                     fmt::join(spec->choices, ", ")));
      }
      set.choices_[key] = text;
      continue;
    }
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    if (begin != end && *begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (text.empty() || ec != std::errc() || ptr != end) {
      throw InputError(fmt::format("{} = '{}': not a number", key, text));
    }
    if (!std::isfinite(value)) throw InputError(fmt::format("{} = '{}': not finite", key, text));
    if (spec->kind == ParameterSpec::Kind::kInteger && value != std::floor(value)) {
      throw InputError(fmt::format("{} = '{}': must be a whole number", key, text));
    }
    const std::string unit = spec->unit.empty() ? "" : " " + spec->unit;
    if (spec->min_exclusive ? !(value > spec->min) : !(value >= spec->min)) {
      throw InputError(fmt::format("{} = {}: must be {} {}{}", key, text,
                                   spec->min_exclusive ? ">" : ">=", spec->min, unit));
    }
    if (!(value <= spec->max)) {
      throw InputError(fmt::format("{} = {}: must be <= {}{}", key, text, spec->max, unit));
    }
    set.numbers_[key] = value;
  }
  return set;
}

}  // namespace ctrlsweep
