#pragma once
// Shell completion generated from the command tree, so it cannot fall out of step with
// the options: `ctrlsweep completion bash` prints a bash completion function for every
// command path (its subcommands and options), with the choices of options whose values
// are a fixed set (CLI11's IsMember "{a,b}" or a help text that starts "a | b"), nothing
// after a numeric option, the scenario names for `simulate`, and file names elsewhere.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ctrlsweep::cli {

// `app` with every command's option tree built.
std::string bash_completion_script(const CLI::App& app, const std::vector<std::string>& scenario_names);

}  // namespace ctrlsweep::cli
