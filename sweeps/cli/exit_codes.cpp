#include "sweeps/cli/exit_codes.hpp"

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/input_error.hpp"
#include "sweeps/cli/commands.hpp"

namespace ctrlsweep::cli {

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{"ctrlsweep: batch parameter sweeps for control design (CRA, CDM, DIDF)",
               "ctrlsweep"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ctrlsweep 0.1.0");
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
  if (!known) {
    err << "ctrlsweep: error: unknown command '" << requested << "' (commands: " << names << ")\n"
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
    // Usage errors read like every other error of the program, with where to look.
    err << "ctrlsweep: error: " << e.what() << "\n";
    const std::vector<std::string> unexpected = app.remaining(/*recurse=*/true);
    if (!unexpected.empty()) {
      err << "ctrlsweep: unrecognised argument(s):";
      for (const std::string& arg : unexpected) err << " '" << arg << "'";
      err << "\n";
    }
    err << "Run 'ctrlsweep --help' (or 'ctrlsweep COMMAND --help') for the options.\n";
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
