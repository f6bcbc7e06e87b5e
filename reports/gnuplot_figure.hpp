#pragma once
// GnuplotFigure: one figure of a report as data plus a gnuplot script. render() writes
// NAME.dat (one gnuplot data block per series), NAME.gp (the script, which reads the
// .dat beside it, so a user can restyle and re-run it with `gnuplot NAME.gp`) and, by
// running gnuplot, NAME.svg for the screen and NAME.pdf for print (pdfcairo, 8 pt text:
// 8.5 cm wide, one journal column, or 17 cm, two, for small multiples). Titles, labels
// and keys are enhanced text (gnuplot_enhanced_string: Greek letters and subscripts,
// everything else literal). When gnuplot is absent or fails, the .dat and .gp are still
// written and the result says why the SVG is missing. A figure of panels (small
// multiples) is one SVG of several plots, its series in one .dat. Every text is encoded for gnuplot
// (text_encoding.hpp), gnuplot runs without a shell, and a failed write throws
// std::runtime_error naming the file.

#include <string>
#include <string_view>
#include <vector>

namespace ctrlsweep::reports {

struct Series {
  std::string title;
  // "lines", "points", "linespoints", "image" (x, y, z rows of a regular grid), "cells"
  // (x, y, z, x_lo, x_hi, y_lo, y_hi rows: a box per grid point, coloured by z)
  std::string style = "lines";
  std::vector<std::vector<double>> rows;  // x, y (, z)
  int point_type = 7;
  // Which colour and dash (figure_style.hpp) it gets; -1: its position among the line series.
  int style_index = -1;
  // Always in the legend, even when it is capped (e.g. the crosses of failed points).
  bool always_in_legend = false;
  // "#rrggbb" in place of style_index's colour (a sequential ramp over a numeric axis).
  std::string colour = {};
};

// An entry of a figure's own legend: a sample line (and marker) standing for a value
// of one factor, with no data behind it.
struct LegendEntry {
  std::string title;
  std::string colour;  // "#rrggbb"
  std::string dash;    // gnuplot dash type
  int point_type = 0;  // 0: no marker
};

struct GnuplotFigure {
  std::string name;      // file stem: letters, digits, - _
  std::string title;
  std::string xlabel, ylabel, zlabel;
  bool log_x = false, log_y = false;
  bool equal_axes = false;  // pole maps, loci
  std::vector<std::string> extra;  // additional gnuplot commands (arrows, labels, ranges)
  std::vector<Series> series;
  // When not empty, the legend: the series are drawn untitled (except those
  // always_in_legend) and these entries are listed instead (apply_factored_style).
  std::vector<LegendEntry> legend;
  std::string caption;   // what the figure shows, for the report text
  // Where the plot's ranges cut data on purpose (a settled-behaviour view, a zoom), why:
  // written into the script before the plot ("# clipped: ..."; figure_check.hpp), and the
  // caption should say so too. Empty: every point lies inside the ranges.
  std::string clipped;
  // Small multiples: when not empty, the figure is a grid of these panels
  // (`panel_columns` a row, each with its own title, labels, extra commands and series)
  // under `title`, with `legend` in a band above them (then no panel has a key; without
  // a legend each panel keys its own series); `series` is not drawn, `extra` applies to
  // every panel before the panel's own.
  std::vector<GnuplotFigure> panels;
  std::size_t panel_columns = 2;
};

// At most this many curves in one plot: a figure with more line series, unless a
// sequential ramp colours them (Series::colour), is drawn as small multiples of at most
// this many each (render does it), never as a legend that leaves some out.
inline constexpr std::size_t kMaxCurvesPerPanel = 8;

struct RenderedFigure {
  std::string name;
  std::string svg;      // file name of the SVG (empty when not rendered)
  std::string pdf;      // file name of the PDF for print (empty when not rendered)
  std::string reason;   // why not rendered
  std::string caption;
  std::string title;
};

// `gnuplot` is the program to run ("" disables rendering, e.g. when it is not installed).
RenderedFigure render(const GnuplotFigure& figure, const std::string& directory, const std::string& gnuplot);

inline constexpr std::size_t kMaxFileStemLength = 120;

// A file name stem for any text: anything but letters, digits, - and _ made _, and a
// text longer than kMaxFileStemLength cut and given a hash of the whole, so that every
// file a report writes has a name the file system accepts, inside its folder.
std::string file_stem(std::string_view text);

// A figure's file stem: file_stem("SWEEP-WHAT").
std::string figure_stem(const std::string& sweep, const std::string& what);

// The gnuplot executable on PATH, or "" when there is none.
std::string find_gnuplot();

// The program a report's --gnuplot names: "" finds it on PATH (and is "" without one),
// "none" is "" (no figures); a name with a '/' must be an executable file, any other name
// one on PATH. Throws InputError naming it otherwise.
std::string resolve_gnuplot(const std::string& requested);

}  // namespace ctrlsweep::reports
