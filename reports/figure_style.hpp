#pragma once
// The conventions every report figure follows, in one place:
//   - colours from the Okabe-Ito palette (distinguishable with the common colour-vision
//     deficiencies; its yellow is left out, it does not read on white) and dash patterns,
//     cycled together: series differ in both colour and dash (a grayscale print tells
//     them apart), and no two of the first 72 share colour and dash;
//   - at most kMaxCurvesPerPanel curves and legend entries in one plot, titles cut to
//     kMaxLegendTitle characters: more are small multiples, or a sequential ramp;
//   - series in natural order: "tau=3.16" before "tau=10", "k=2" before "k=10";
//   - axis labels with their unit, from the scenario's parameter schema and the signals'
//     physical units;
//   - a perceptual (viridis-like) palette for maps, its label clear of the ticks.

#include <string>
#include <string_view>
#include <vector>

#include "reports/gnuplot_figure.hpp"

namespace ctrlsweep::reports {

inline constexpr std::size_t kMaxLegendEntries = kMaxCurvesPerPanel;
inline constexpr std::size_t kMaxLegendTitle = 40;

// Okabe & Ito (2008), without yellow: blue, vermillion, bluish green, reddish purple,
// orange, sky blue, black; then Tol's wine in yellow's place, so that the eight curves a
// plot may hold never repeat a colour.
inline constexpr const char* kSeriesColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                                 "#E69F00", "#56B4E9", "#000000", "#882255"};
inline constexpr std::size_t kSeriesColourCount = std::size(kSeriesColours);

// Dash patterns: solid, gnuplot's four predefined ones, then four of our own. Colour and
// dash advance together (8 and 9 coprime), so the styles of indices below
// kSeriesColourCount * kDashCount differ, and consecutive series differ in both.
inline constexpr std::size_t kDashCount = 9;

// The colour and gnuplot dash type ("1" solid, "2".."5", or a pattern "(a,b,...)") of
// series `index`.
std::string series_colour(std::size_t index);
std::string series_dash(std::size_t index);
// The style index of colour `colour` with dash `dash`: series_colour(style_index(c, d))
// is colour c and series_dash(...) dash d, for c < kSeriesColourCount, d < kDashCount.
int style_index(std::size_t colour, std::size_t dash);
// A sequential colour at position 0 <= t <= 1 (viridis, its light yellow end left out so
// every colour reads on white): for a family over an ordered parameter.
std::string ramp_colour(double t);

// Markers for series told apart by their points (one per method): filled circle, open
// square, filled triangle, open diamond, ...; the open ones larger, so that a series
// drawn over another one leaves it visible.
int series_point_type(std::size_t index);
double point_size(int point_type);

// Styles series that differ in two factors, e.g. the method and a grid value: dash and
// marker per value of the first, colour per value of the second, and a legend naming
// each value once (so 2 x 3 series need 5 entries, not 6). `factors[i]` is series i's
// (first, second) value; "" as a second value means none (the method uses none of those
// parameters) and gets no colour entry. Series marked always_in_legend keep their own
// entry and need no factors. Where one plot would hold more than kMaxCurvesPerPanel
// curves or legend entries, the figure becomes small multiples instead: one panel per
// first value (titled with it), each series there its second value's colour and dash,
// and one legend of the second values. Returns false and changes nothing when either
// factor has a single value or the first more values than there are dashes, or more
// second values than colours and they are not numbers of one key (then a sequential ramp,
// ramp_colour, colours them in order and the legend samples it, first and last included).
// `allow_panels` false: one plot whatever the count (for series a caller has already
// spread over panels of its own).
bool apply_factored_style(GnuplotFigure& figure, const std::vector<std::pair<std::string, std::string>>& factors,
                          bool allow_panels = true);

// Series titled KEY=NUMBER, one key, more than kMaxCurvesPerPanel of them (an ordered
// parameter, k or tau of a family): a sequential ramp in the values' order (ramp_colour,
// dark to light, so that a grayscale print keeps the order), the dash and marker cycling
// with the value, and a legend that samples the ramp (first and last value included, at
// most kMaxCurvesPerPanel entries with the figure's always_in_legend series). Returns false
// and changes nothing otherwise (render applies it before splitting a crowded figure).
bool apply_ramp_style(GnuplotFigure& figure);

// a < b with runs of digits (a decimal number, with sign and exponent) compared by value.
bool natural_less(std::string_view a, std::string_view b);

// "w_d (rad/s)" from the scenario's schema; the key alone when it has no unit or the
// scenario is unknown.
std::string axis_label(std::string_view scenario, std::string_view key);
// The keys (in order) that points of `method` read: the DIDF coefficients are left out
// of `none`'s labels, CRA's alpha out of CDM's (Scenario::uses_parameter). All of them
// when the scenario is unknown.
std::vector<std::string> keys_used_by(std::string_view scenario, std::string_view method,
                                      const std::vector<std::string>& keys);

// A trace signal with its unit: "theta1 (rad)", "u (N m)", "w_hat (rad/s)", "y".
std::string signal_label(std::string_view family, std::string_view signal);

// A figure title in words for a trace signal: "Output y(t)", "Control input u(t)",
// "Link angle theta1(t)"; the signal alone when it has no name here.
std::string signal_title(std::string_view family, std::string_view signal);
// A metric's label as the start of a title: its first letter capitalised, its unit left
// out ("attenuation (dB)" -> "Attenuation").
std::string metric_title(std::string_view label);

// A legend title no longer than kMaxLegendTitle characters.
std::string legend_title(std::string_view title);

// True when the values (at least 3, all positive) are evenly spaced on a log scale over
// more than a decade: a logspace axis.
bool log_spaced(std::vector<double> values);

// The y range that shows a trace's settled behaviour: the values' 1st..99th percentile
// band, widened by 10 %; `clipped` is true when some values lie outside it.
struct TraceRange {
  double low = 0.0, high = 1.0;
  bool clipped = false;
};
TraceRange trace_range(const std::vector<double>& values);

// The time after which every curve stays within 2 % of its range around its final
// value; the figure's time axis ends a little after it.
double settled_time(const std::vector<std::vector<std::vector<double>>>& curves);

}  // namespace ctrlsweep::reports
