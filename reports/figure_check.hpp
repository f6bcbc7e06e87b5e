#pragma once
// A check of rendered figures against the conventions of the report's figures
// (figure_style.hpp), from the files a reader gets: NAME.gp, NAME.dat and NAME.svg. It
// reads what is drawn, not how the figure was built, so it also judges a script a user
// has edited. Rules, each a FigureProblem::rule:
//   "white-stroke"     a line, mark or outline stroked in white (or near it) in the SVG:
//                      invisible on the white page;
//   "same-style"       two series of one plot, or two entries of one legend, with the same
//                      colour, dash and marker;
//   "outside-range"    data of a plot outside the ranges it sets (or not positive on a log
//                      axis), unless the script declares the cut with a "# clipped: why"
//                      comment before the plot (and the caption says so);
//   "crowded"          more than kMaxCurvesPerPanel labelled entries in one key;
//   "no-unit"          an axis whose label names a quantity with a unit (a scenario
//                      parameter of the catalog, time, frequency, a headline metric)
//                      without that unit in parentheses.
// Only the first pass of the script (the screen's SVG) is read: the print pass repeats
// its commands.

#include <filesystem>
#include <string>
#include <vector>

namespace ctrlsweep::reports {

struct FigureProblem {
  std::string figure;  // file stem
  std::string rule;
  std::string detail;
};

// The problems of the figure whose script is `gp` (its .dat and .svg beside it).
// Throws std::runtime_error when a file cannot be read.
std::vector<FigureProblem> check_figure(const std::filesystem::path& gp);

// check_figure for every .gp in `directory`, in name order.
std::vector<FigureProblem> check_figures(const std::filesystem::path& directory);

}  // namespace ctrlsweep::reports
