#pragma once
// The figures a report draws for one sweep, from its stored points and traces:
//   - the family's headline metrics against each numeric axis, one series per method
//     (and per combination of the other axes when there are few), failed points drawn
//     as crosses along the top edge with their status in the legend, never dropped;
//   - a heat map per method when the grid has exactly two numeric axes;
//   - the stored time traces, one figure per signal.
// Only the points `filter` keeps are drawn (the reader's --show).

#include <vector>

#include "reports/gnuplot_figure.hpp"
#include "reports/report_data.hpp"
#include "reports/series_filter.hpp"

namespace ctrlsweep::reports {

std::vector<GnuplotFigure> sweep_figures(const storage::Database& db, const SweepInfo& sweep,
                                         const SeriesFilter& filter = {});

// The metrics a family's figures show: {column, axis label}.
std::vector<std::pair<std::string, std::string>> headline_metrics(const std::string& family);

}  // namespace ctrlsweep::reports
