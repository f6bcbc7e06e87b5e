#include "engine/scenario/scenario.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep {

std::string_view to_string(Family family) {
  switch (family) {
    case Family::kDisturbance: return "disturbance";
    case Family::kTransient: return "transient";
    case Family::kPendubot: return "pendubot";
  }
  return "?";
}

Family parse_family(std::string_view name) {
  for (Family family : kFamilies) {
    if (to_string(family) == name) return family;
  }
  throw InputError(fmt::format("unknown scenario family '{}' (known: disturbance, transient, pendubot)", name));
}

Cell real_cell(double value) {
  if (std::isnan(value)) return std::monostate{};
  return value;
}

void CellRow::set(std::string_view name, Cell value) {
  // Scenarios set their cells mostly in column order: search from after the last one set
  // (one comparison per call instead of half the row), wrapping around.
  const std::size_t n = columns_->size();
  for (std::size_t step = 0, i = next_ < n ? next_ : 0; step < n; ++step, i = i + 1 < n ? i + 1 : 0) {
    if ((*columns_)[i].name == name) {
      cells_[i] = std::move(value);
      next_ = i + 1;
      return;
    }
  }
  throw std::logic_error(fmt::format("no result column '{}'", name));
}

}  // namespace ctrlsweep
