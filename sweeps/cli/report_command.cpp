// ctrlsweep report: HTML, Markdown and CSV from a results database.
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include "reports/report_writer.hpp"
#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/exit_codes.hpp"
#include "sweeps/stop_signal.hpp"

namespace ctrlsweep::cli {

void build_report_command(CLI::App& report, const CommandContext& context) {
  std::ostream& out = context.out;
  auto o = std::make_shared<reports::ReportOptions>();
  CLI::App* cmd = &report;
  cmd->add_option("--db", o->database, "SQLite results database")->required();
  cmd->add_option("--sweep", o->sweep, "only this sweep (default: all)");
  cmd->add_option("--out", o->directory, "output directory (created if missing)")->required();
  cmd->add_option("--gnuplot", o->gnuplot, "gnuplot program (default: from PATH; 'none': no figures)");
  cmd->add_option("--show", o->show,
                  "KEY=V1,V2,...: figures draw only the points whose grid value KEY is one of these (repeat for "
                  "more keys; tables, CSV and findings keep every point), e.g. --show k=1,2 --show base=butterworth6")
      ->type_name("KEY=VALUES")
      ->allow_extra_args(false);
  std::ostream& err = context.err;
  int& exit_code = context.exit_code;
  cmd->callback([o, &out, &err, &exit_code] {
    // SIGINT/SIGTERM stop the report between files (each file is written whole or not at
    // all): exit 130.
    const StopSignal stop;
    o->stop_requested = [&stop] { return stop.requested(); };
    reports::ReportSummary s;
    try {
      s = reports::write_report(*o);
    } catch (const reports::ReportInterrupted& e) {
      err << "ctrlsweep: " << e.what() << "\n";
      exit_code = kExitInterrupted;
      return;
    }
    out << fmt::format("report: {} sweep(s), {} figure(s){}, {} finding(s)\n  {}\n  {}\n", s.sweeps, s.figures,
                       s.figures_missing ? fmt::format(" ({} not rendered: see the report)", s.figures_missing) : "",
                       s.findings, s.html, s.markdown);
  });
}

}  // namespace ctrlsweep::cli
