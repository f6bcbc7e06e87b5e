#pragma once
// Registration of the CLI's subcommands. Each command writes its result to `out`
// (a readable table by default, JSON with --json) and reports bad input by throwing
// InputError, which run_cli() turns into exit code 2.

#include <iosfwd>

#include <CLI/CLI.hpp>

namespace ctrlsweep::cli {

void add_design_commands(CLI::App& app, std::ostream& out);
void add_analyze_commands(CLI::App& app, std::ostream& out);
// Needs the `design` subcommand to exist (adds `design didf`). `exit_code` receives a
// non-zero status for runs that end in a solver error or an interruption.
void add_disturbance_commands(CLI::App& app, std::ostream& out, int& exit_code);

}  // namespace ctrlsweep::cli
