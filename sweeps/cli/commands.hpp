#pragma once
// Registration of the CLI's subcommands. Each command writes its result to `out`
// (a readable table by default, JSON with --json) and reports bad input by throwing
// InputError, which run_cli() turns into exit code 2.

#include <iosfwd>

#include <CLI/CLI.hpp>

namespace ctrlsweep::cli {

void add_design_commands(CLI::App& app, std::ostream& out);
void add_analyze_commands(CLI::App& app, std::ostream& out);

}  // namespace ctrlsweep::cli
