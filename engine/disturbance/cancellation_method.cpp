#include "cancellation_method.hpp"

#include <fmt/format.h>

#include "../input_error.hpp"

namespace ctrlsweep::disturbance {

std::string_view to_string(Method method) {
  switch (method) {
    case Method::kNone: return "none";
    case Method::kDidf: return "didf";
    case Method::kDidfAveraged: return "didf_averaged";
    case Method::kAfcKnown: return "afc_known";
    case Method::kAfcFixed: return "afc_fixed";
    case Method::kAdaptiveIndirect: return "adaptive_indirect";
    case Method::kAdaptivePll: return "adaptive_pll";
  }
  return "none";
}

Method parse_method(std::string_view name) {
  for (Method m : kAllMethods) if (to_string(m) == name) return m;
  throw InputError(fmt::format("unknown method '{}' (expected none, didf, didf_averaged, "
                               "afc_known, afc_fixed, adaptive_indirect or adaptive_pll)",
                               name));
}

bool is_didf(Method method) { return method == Method::kDidf || method == Method::kDidfAveraged; }

bool is_adaptive(Method method) {
  return method == Method::kAfcKnown || method == Method::kAfcFixed ||
         method == Method::kAdaptiveIndirect || method == Method::kAdaptivePll;
}

}  // namespace ctrlsweep::disturbance
