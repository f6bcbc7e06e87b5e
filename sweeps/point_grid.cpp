#include "sweeps/point_grid.hpp"

#include <limits>

#include <fmt/format.h>

#include "sweeps/point_key.hpp"

namespace ctrlsweep {
namespace {

void append_json_string(std::string& out, const std::string& text) {
  out += '"';
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", static_cast<int>(c));
      continue;
    }
    out += c;
  }
  out += '"';
}

}  // namespace

std::string parameters_json(const ParameterSchema& schema, const std::vector<const ParameterValue*>& values) {
  std::string out = "{";
  for (const ParameterValue* v : values) {
    const ParameterSpec& spec = schema.specs()[v->index];
    if (out.size() > 1) out += ',';
    append_json_string(out, spec.name);
    out += ':';
    if (spec.is_text()) append_json_string(out, v->text);
    else if (v->canonical.empty()) out += "null";
    else out += v->canonical;
  }
  out += '}';
  return out;
}

PointGrid::PointGrid(const SweepSpec& spec) : spec_(&spec) {
  // A results file numbers a sweep's points below 2^32 (storage/schema.hpp); the
  // products are checked before they are formed, so no extent can overflow them.
  const auto too_many = [&] {
    std::string extents;
    for (const auto& dimension : spec.dimensions) {
      extents += fmt::format("{}{}", extents.empty() ? "" : " x ", spec.axes[dimension.front()].values.size());
    }
    return SpecError(fmt::format("{}: the grid has more than {} points ({} methods x {}); one sweep holds at most "
                                 "that many: split the grid into several sweeps",
                                 spec.path, kMaxGridPoints, spec.methods.size(), extents));
  };
  for (const auto& dimension : spec.dimensions) {
    const auto extent = static_cast<std::int64_t>(spec.axes[dimension.front()].values.size());
    if (per_method_ > kMaxGridPoints / extent) throw too_many();
    per_method_ *= extent;
    extents_.push_back(extent);
  }
  const auto methods = static_cast<std::int64_t>(spec.methods.size());
  if (per_method_ > kMaxGridPoints / methods) throw too_many();
  size_ = per_method_ * methods;
}

GridPoint PointGrid::point(std::int64_t index) const {
  GridPoint p;
  p.index = index;
  p.values = spec_->base;
  std::vector<const ParameterValue*> grid_values;
  const ParameterValue& method = spec_->methods[static_cast<std::size_t>(index / per_method_)];
  p.values.assign(method);
  grid_values.push_back(&method);
  p.method = method.text;
  std::int64_t rest = index % per_method_;
  std::vector<std::int64_t> digits(extents_.size());
  for (std::size_t d = extents_.size(); d-- > 0;) {
    digits[d] = rest % extents_[d];
    rest /= extents_[d];
  }
  for (std::size_t d = 0; d < extents_.size(); ++d) {
    for (int axis : spec_->dimensions[d]) {
      const ParameterValue& v = spec_->axes[axis].values[static_cast<std::size_t>(digits[d])];
      p.values.assign(v);
      grid_values.push_back(&v);
    }
  }
  p.params_json = parameters_json(spec_->base.schema(), grid_values);
  p.key = point_key(spec_->scenario->name(), p.values);
  return p;
}

}  // namespace ctrlsweep
