#pragma once
// write_report(): a report of a results database, from the database alone:
//   DIR/index.html   self-contained (figures inline as SVG, no external files needed)
//   DIR/report.md    the same text, figures linked from figures/
//   DIR/csv/SWEEP.csv  every stored point of each sweep (its family view)
//   DIR/figures/NAME.svg, NAME.dat, NAME.gp  each figure with its data and script
// Sweeps still running or interrupted are reported with their counts and marked
// partial. Without gnuplot the tables and findings are still written and each missing
// figure is listed with the reason.

#include <string>
#include <vector>

namespace ctrlsweep::reports {

struct ReportOptions {
  std::string database;
  std::string sweep;      // only this sweep ("" = all)
  std::string directory;  // created if missing
  std::string gnuplot;    // program; "" = look it up on PATH; "none" = do not render
};

struct ReportSummary {
  int sweeps = 0;
  int figures = 0;
  int figures_missing = 0;
  int findings = 0;
  std::string html, markdown;  // paths written
};

// Throws InputError for an unknown sweep or an unusable database or directory.
ReportSummary write_report(const ReportOptions& options);

}  // namespace ctrlsweep::reports
