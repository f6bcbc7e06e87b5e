#pragma once
// The model a workspace evaluated last: the parsed text and its transfer function or
// realization at the model parameters' values, reused while the text and those values
// repeat (a sweep over k, the design or the scaling of one plant evaluates it once per
// thread, not once per point). The checks of disturbance::point_model (unknown names,
// names without a value) still run at every call, with the same messages; what is cached
// depends only on the text, the label and the values, so a hit returns exactly what a
// fresh evaluation would. Copyable and movable; one per workspace (not thread-safe).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/models/model_expression.hpp"
#include "engine/models/state_space.hpp"
#include "engine/models/transfer_function.hpp"
#include "engine/scenario/parameter_schema.hpp"

namespace ctrlsweep {

class PointModelCache {
 public:
  // disturbance::point_model(text, label, values), parsed once per text and label.
  const ModelExpression& model(const std::string& text, std::string_view label, const ParameterSet& values);
  // model(...).transfer_function / state_space at `values` (errors as those throw).
  const TransferFunction& transfer_function(const std::string& text, std::string_view label,
                                            const ParameterSet& values);
  const StateSpace& state_space(const std::string& text, std::string_view label, const ParameterSet& values);

 private:
  // Whether the values of the model's names equal those of the cached evaluation (and
  // records them for the next one when not).
  bool same_values(const ParameterSet& values);
  // model(...), with the cached evaluations dropped unless the values are the same.
  const ModelExpression& model_at(const std::string& text, std::string_view label, const ParameterSet& values);

  std::optional<ModelExpression> model_;
  std::vector<double> values_;  // of model_->names(), in order, at the cached evaluation
  std::optional<TransferFunction> transfer_function_;
  std::optional<StateSpace> state_space_;
};

}  // namespace ctrlsweep
