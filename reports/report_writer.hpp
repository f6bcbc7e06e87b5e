#pragma once
// write_report(): a report of a results database, from the database alone:
//   DIR/index.html   self-contained (figures inline as SVG, no external files needed)
//   DIR/report.md    the same text, figures linked from figures/
//   DIR/csv/SWEEP.csv  every stored point of each sweep (its family view)
//   DIR/figures/NAME.svg, NAME.dat, NAME.gp  each figure with its data and script
// Sweeps still running or interrupted are reported with their counts and marked
// partial. Without gnuplot the tables and findings are still written and each missing
// figure is listed with the reason.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ctrlsweep::reports {

struct ReportOptions {
  std::string database;
  std::string sweep;      // only this sweep ("" = all)
  std::string directory;  // created if missing; new, empty or an earlier report's (report_folder.hpp)
  std::string gnuplot;    // program; "" = look it up on PATH; "none" = do not render
  // "KEY=V1,V2,...": the figures draw only those points (series_filter.hpp); each key
  // must be an axis (or the method) of a reported sweep.
  std::vector<std::string> show;
  // Polled between files (and every few thousand CSV rows); true makes write_report
  // stop, remove its partial file and throw ReportInterrupted. Empty: never stops.
  std::function<bool()> stop_requested;
};

// A report stopped by ReportOptions::stop_requested (`ctrlsweep report` exits 130).
class ReportInterrupted : public std::runtime_error {
 public:
  ReportInterrupted() : std::runtime_error("report interrupted: files written so far are complete, index.html not updated") {}
};

struct ReportSummary {
  int sweeps = 0;
  int figures = 0;
  int figures_missing = 0;
  int findings = 0;
  std::string html, markdown;  // paths written
};

// Throws InputError for an unknown sweep or an unusable database or directory (a sweep
// name in the file that breaks the spec's naming rule included), std::runtime_error
// naming the file when a write fails. Every file is written under a temporary name and
// renamed into place; index.html and report.md come last.
ReportSummary write_report(const ReportOptions& options);

}  // namespace ctrlsweep::reports
