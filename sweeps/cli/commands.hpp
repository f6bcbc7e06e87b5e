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
// run, status, query, merge. Progress goes to `err`; `exit_code` becomes 130 when a run
// is interrupted.
void add_sweep_commands(CLI::App& app, std::ostream& out, std::ostream& err, int& exit_code);
void add_report_command(CLI::App& app, std::ostream& out);

}  // namespace ctrlsweep::cli
