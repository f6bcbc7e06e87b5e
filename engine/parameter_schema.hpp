#pragma once
// ParameterSchema: the typed, documented parameters of a scenario (name, default, unit,
// range, one-line description) and their validation. Values arrive as text (from
// `--set key=value` or a sweep spec) and are checked here, so every front end reports the
// same message for the same mistake: it names the key, the value and the rule broken.

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace ctrlsweep {

struct ParameterSpec {
  enum class Kind { kReal, kInteger, kChoice };
  std::string name;
  Kind kind = Kind::kReal;
  double default_value = std::numeric_limits<double>::quiet_NaN();  // NaN: derived
  std::string default_text;  // for choices, or how a derived default is obtained
  std::vector<std::string> choices;
  std::string unit;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::string description;
};

// Resolved values: every parameter of the schema, defaults filled in.
class ParameterSet {
 public:
  double number(const std::string& name) const;            // NaN when derived and not given
  const std::string& choice(const std::string& name) const;
  bool given(const std::string& name) const { return given_.count(name) > 0; }

 private:
  friend class ParameterSchema;
  std::map<std::string, double> numbers_;
  std::map<std::string, std::string> choices_;
  std::map<std::string, bool> given_;
};

class ParameterSchema {
 public:
  explicit ParameterSchema(std::vector<ParameterSpec> specs) : specs_(std::move(specs)) {}
  const std::vector<ParameterSpec>& specs() const { return specs_; }
  const ParameterSpec* find(const std::string& name) const;

  // Throws InputError for an unknown key (naming the scenario), a value that is not a
  // number / not an integer / not finite, out of range, or not one of the choices.
  ParameterSet resolve(const std::vector<std::pair<std::string, std::string>>& overrides,
                       const std::string& scenario) const;

 private:
  std::vector<ParameterSpec> specs_;
};

}  // namespace ctrlsweep
