#pragma once
// Figures recomputed with the engine from a sweep's stored parameters (the database
// holds the designs, not every curve): the root locus in l and the Nyquist plot with the
// -1/N locus for DIDF sweeps with an l axis (DIDF Fig. 9-10), and for transient and
// Pendubot sweeps the pole map, the frequency responses and the coefficient diagram of
// the stored closed-loop polynomials (CRA Fig. 3-11, 19), one set per base polynomial
// when a sweep scales several. Only polynomials of points `filter` keeps are drawn.

#include <vector>

#include "reports/gnuplot_figure.hpp"
#include "reports/report_data.hpp"
#include "reports/series_filter.hpp"

namespace ctrlsweep::reports {

std::vector<GnuplotFigure> design_figures(const storage::Database& db, const SweepInfo& sweep,
                                          const SeriesFilter& filter = {});

}  // namespace ctrlsweep::reports
