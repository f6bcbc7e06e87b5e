#pragma once
// InputError: the one exception type the engine throws when a caller's input breaks a
// documented contract (zero leading coefficient, unstable polynomial where a settled
// response is required, uncontrollable pair, ...). The CLI maps it to exit code 2;
// any other exception is a runtime failure (exit 1).

#include <stdexcept>
#include <string>

namespace ctrlsweep {

class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace ctrlsweep
