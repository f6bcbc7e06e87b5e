#include "sweeps/cli/exit_codes.hpp"

#include <ostream>
#include <string>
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
  add_design_commands(app, out);
  add_analyze_commands(app, out);
  int exit_code = kExitOk;
  add_disturbance_commands(app, out, exit_code);
  add_sweep_commands(app, out, err, exit_code);
  add_report_command(app, out);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and version requests come here too, with exit code 0.
    const int code = app.exit(e, out, err);
    if (code == 0) return kExitOk;
    const std::vector<std::string> unexpected = app.remaining(/*recurse=*/true);
    if (!unexpected.empty()) {
      err << "ctrlsweep: unrecognised argument(s):";
      for (const std::string& arg : unexpected) err << " '" << arg << "'";
      err << "\n";
    }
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
