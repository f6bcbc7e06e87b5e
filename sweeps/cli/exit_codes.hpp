#pragma once
// The CLI contract: exit 0 ok, 1 runtime failure, 2 bad input or usage,
// 130 interrupted. run_cli() is the whole program with injectable streams, so tests can
// exercise it in-process; main() only forwards to it.

#include <iosfwd>

namespace ctrlsweep::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitRuntimeFailure = 1,
  kExitBadInput = 2,
  kExitInterrupted = 130,
};

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace ctrlsweep::cli
