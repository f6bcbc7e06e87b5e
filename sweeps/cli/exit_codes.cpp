#include "sweeps/cli/exit_codes.hpp"

#include <algorithm>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "sweeps/cli/commands.hpp"

namespace ctrlsweep::cli {
namespace {

// The deepest command a failed parse reached, and its name as typed ("ctrlsweep run").
std::pair<const CLI::App*, std::string> failed_command(const CLI::App& app) {
  const CLI::App* at = &app;
  std::string path = "ctrlsweep";
  for (;;) {
    const std::vector<const CLI::App*> parsed = at->get_subcommands([](const CLI::App* sub) { return sub->parsed(); });
    if (parsed.empty()) break;
    at = parsed.front();
    path += " " + at->get_name();
  }
  return {at, path};
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  constexpr const char* kVersion = "ctrlsweep 0.1.0";
  // A line that asks only for the version needs no parser: building even the top level's
  // command list (eleven CLI11 apps) is most of what `ctrlsweep --version` would cost
  // beyond starting a process.
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    out << kVersion << "\n";
    return kExitOk;
  }
  CLI::App app{"ctrlsweep: batch parameter sweeps for control design (CRA, CDM, DIDF)",
               "ctrlsweep"};
  app.require_subcommand(1);
  app.set_version_flag("--version", kVersion);
  int exit_code = kExitOk;
  const CommandContext context{out, err, exit_code};
  // The top level has only flags, so the first word that is not an option names the
  // command; only that one gets its option tree.
  std::string_view requested;
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') {
      requested = argv[i];
      break;
    }
  }
  bool known = requested.empty();
  std::string names;
  for (const TopLevelCommand& command : top_level_commands()) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    if (requested == command.name) {
      command.build(*sub, context);
      known = true;
    }
    names += names.empty() ? command.name : std::string(", ") + command.name;
  }
  add_examples(app, "");
  if (!known) {
    std::vector<std::string_view> commands;
    for (const TopLevelCommand& command : top_level_commands()) commands.emplace_back(command.name);
    err << "ctrlsweep: error: unknown command '" << requested << "' (commands: " << names << ")"
        << did_you_mean(requested, commands) << "\n"
        << "Run 'ctrlsweep --help' for what each does.\n";
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version requests come here too, with exit code 0.
    if (e.get_exit_code() == 0) {
      (void)app.exit(e, out, err);
      return kExitOk;
    }
    // Usage errors read like every other error of the program, with the usage of the
    // command that refused them and where to look. A word where a subcommand belongs is
    // named as an unknown command, with the closest one.
    const auto [command, path] = failed_command(app);
    const std::vector<std::string> unexpected = app.remaining(/*recurse=*/true);
    const std::vector<const CLI::App*> subcommands =
        command->get_subcommands([](const CLI::App*) { return true; });
    if (!subcommands.empty() && !unexpected.empty() && unexpected.front().rfind('-', 0) != 0) {
      std::vector<std::string_view> commands;
      for (const CLI::App* sub : subcommands) commands.push_back(sub->get_name());
      err << "ctrlsweep: error: unknown command '" << unexpected.front() << "' for '" << path << "' (commands: "
          << fmt::format("{}", fmt::join(commands, ", ")) << ")" << did_you_mean(unexpected.front(), commands) << "\n";
    } else if (const auto dashed = std::find_if(unexpected.begin(), unexpected.end(),
                                                [](const std::string& word) { return word.rfind('-', 0) == 0; });
               dashed != unexpected.end()) {
      // An option the command does not have (CLI11 reports it as a missing subcommand or
      // as arguments "not expected", in no particular order).
      std::vector<std::string> option_names;
      for (const CLI::Option* option : command->get_options()) {
        for (const std::string& name : option->get_lnames()) option_names.push_back("--" + name);
      }
      const std::vector<std::string_view> options(option_names.begin(), option_names.end());
      const std::string option = dashed->substr(0, dashed->find('='));
      err << "ctrlsweep: error: unknown option '" << option << "' for '" << path << "'" << did_you_mean(option, options)
          << "\n";
    } else {
      err << "ctrlsweep: error: " << e.what() << "\n";
    }
    if (const auto formatter = std::dynamic_pointer_cast<CLI::Formatter>(command->get_formatter())) {
      err << formatter->make_usage(command, path);
    }
    err << "Run '" << path << " --help' for " << (command == &app ? "the commands" : "every option, its default and an example")
        << ".\n";
    return kExitBadInput;
  } catch (const InputError& e) {
    err << "ctrlsweep: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << "ctrlsweep: runtime failure: " << e.what() << "\n";
    return kExitRuntimeFailure;
  }
  return exit_code;
}

}  // namespace ctrlsweep::cli
