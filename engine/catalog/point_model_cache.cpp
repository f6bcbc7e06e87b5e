#include "engine/catalog/point_model_cache.hpp"

#include "engine/common/same_bits.hpp"
#include "engine/disturbance/scenarios.hpp"

namespace ctrlsweep {

const ModelExpression& PointModelCache::model(const std::string& text, std::string_view label,
                                              const ParameterSet& values) {
  if (!model_ || model_->text() != text || model_->label() != label) {
    model_.reset();
    transfer_function_.reset();
    state_space_.reset();
    values_.clear();
    model_.emplace(ModelExpression::parse(text, label));
  }
  disturbance::check_model_names(*model_, values);
  return *model_;
}

bool PointModelCache::same_values(const ParameterSet& values) {
  const std::vector<NameUse>& names = model_->names();
  bool same = values_.size() == names.size();
  for (std::size_t i = 0; same && i < names.size(); ++i) {
    const double value = values.number(names[i].name);
    same = same_bits(std::span(&values_[i], 1), std::span(&value, 1));  // -0.0 is not 0.0 here
  }
  if (!same) {
    values_.clear();
    for (const NameUse& use : names) values_.push_back(values.number(use.name));
  }
  return same;
}

const ModelExpression& PointModelCache::model_at(const std::string& text, std::string_view label,
                                                 const ParameterSet& values) {
  const ModelExpression& m = model(text, label, values);
  if (!same_values(values)) {
    transfer_function_.reset();
    state_space_.reset();
  }
  return m;
}

const TransferFunction& PointModelCache::transfer_function(const std::string& text, std::string_view label,
                                                           const ParameterSet& values) {
  const ModelExpression& m = model_at(text, label, values);
  if (!transfer_function_) {
    transfer_function_.emplace(m.transfer_function([&](std::string_view name) { return values.number(name); }));
  }
  return *transfer_function_;
}

const StateSpace& PointModelCache::state_space(const std::string& text, std::string_view label,
                                               const ParameterSet& values) {
  const ModelExpression& m = model_at(text, label, values);
  if (!state_space_) state_space_.emplace(m.state_space([&](std::string_view name) { return values.number(name); }));
  return *state_space_;
}

}  // namespace ctrlsweep
