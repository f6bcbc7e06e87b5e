#pragma once
// The CLI's top-level subcommands. Each command writes its result to `out` (a readable
// table by default, JSON with --json) and reports bad input by throwing InputError,
// which run_cli() turns into exit code 2.
//
// run_cli() creates every top-level subcommand from its name and description, but
// builds the options, sub-subcommands and callback (`build`) only of the one named on
// the command line: `--help` lists the others from name and description alone, and a
// command that does no work (`--version`) constructs no option tree at all.

#include <iosfwd>
#include <span>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

namespace ctrlsweep::cli {

// What a command's callback writes to and reports through. `exit_code` receives a
// non-zero status for runs that end in a solver error (1) or an interruption (130).
struct CommandContext {
  std::ostream& out;
  std::ostream& err;
  int& exit_code;
};

struct TopLevelCommand {
  const char* name;
  const char* description;
  // Adds the options, sub-subcommands and callback to `command` (already named).
  void (*build)(CLI::App& command, const CommandContext& context);
};

// In the order --help lists them.
std::span<const TopLevelCommand> top_level_commands();

void build_design_command(CLI::App& design, const CommandContext& context);
void build_compare_command(CLI::App& compare, const CommandContext& context);
void build_analyze_command(CLI::App& analyze, const CommandContext& context);
void build_scenarios_command(CLI::App& scenarios, const CommandContext& context);
void build_simulate_command(CLI::App& simulate, const CommandContext& context);
void build_run_command(CLI::App& run, const CommandContext& context);
void build_status_command(CLI::App& status, const CommandContext& context);
void build_query_command(CLI::App& query, const CommandContext& context);
void build_merge_command(CLI::App& merge, const CommandContext& context);
void build_report_command(CLI::App& report, const CommandContext& context);

void build_completion_command(CLI::App& completion, const CommandContext& context);

// Adds every top-level command to `app` with its whole option tree (for the completion).
void build_every_command(CLI::App& app, const CommandContext& context);

// The example shown at the end of a command's --help ("" for none); `path` as typed
// after `ctrlsweep` ("design cra"; "" for the program itself).
std::string_view command_example(std::string_view path);
// Sets the footer of `command` and its subcommands from command_example().
void add_examples(CLI::App& command, const std::string& path);

// `design didf`, defined with the disturbance commands.
void add_design_didf(CLI::App& design, std::ostream& out);

}  // namespace ctrlsweep::cli
