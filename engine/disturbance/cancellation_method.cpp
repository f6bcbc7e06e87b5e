#include "engine/disturbance/cancellation_method.hpp"

#include <array>
#include <initializer_list>
#include <utility>

#include <fmt/format.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"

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
  std::vector<std::string_view> known;
  for (Method m : kAllMethods) known.push_back(to_string(m));
  throw InputError(unknown_name("method", name, known));
}

bool is_didf(Method method) { return method == Method::kDidf || method == Method::kDidfAveraged; }

bool is_adaptive(Method method) {
  return method == Method::kAfcKnown || method == Method::kAfcFixed ||
         method == Method::kAdaptiveIndirect || method == Method::kAdaptivePll;
}

bool method_uses_parameter(Method method, std::string_view parameter) {
  using enum Method;
  const auto bits = [](std::initializer_list<Method> methods) {
    unsigned mask = 0;
    for (const Method m : methods) mask |= 1u << static_cast<unsigned>(m);
    return mask;
  };
  const unsigned didf = bits({kDidf, kDidfAveraged});
  const unsigned adaptive = bits({kAfcKnown, kAfcFixed, kAdaptiveIndirect, kAdaptivePll});
  // Who reads each method-specific parameter (the defaults count: g follows w0 and tau_a,
  // g1 follows g).
  const std::array<std::pair<std::string_view, unsigned>, 17> users = {{
      {"w0", didf | adaptive},
      {"design", didf},
      {"kp", didf},
      {"kq", didf},
      {"l", didf},
      {"injection", didf},
      {"shifter", didf},
      {"rho", bits({kDidf})},
      {"theta2", bits({kDidf})},
      {"tau_a", adaptive},
      {"g", adaptive},
      {"lambda", bits({kAdaptiveIndirect})},
      {"forgetting", bits({kAdaptiveIndirect})},
      {"g1", bits({kAdaptivePll})},
      {"g2", bits({kAdaptivePll})},
      {"a", bits({kAdaptivePll})},
      {"b", bits({kAdaptivePll})},
  }};
  for (const auto& [name, mask] : users) {
    if (name == parameter) return (mask >> static_cast<unsigned>(method) & 1u) != 0;
  }
  return true;
}

}  // namespace ctrlsweep::disturbance
