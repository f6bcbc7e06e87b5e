// The figure conventions: distinct colour and dash for every series, natural legend
// order, units in labels, logspace detection, trace ranges that a start-up spike does
// not set, the settled end of a family of responses, and a capped legend.
#include "reports/figure_style.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "reports/gnuplot_figure.hpp"

namespace ctrlsweep::reports {
namespace {

TEST(FigureStyle, EverySeriesOfAFigureHasItsOwnColourAndDash) {
  std::set<std::pair<std::string, std::string>> seen;
  for (std::size_t i = 0; i < kSeriesColourCount * kDashCount; ++i) EXPECT_TRUE(seen.insert({series_colour(i), series_dash(i)}).second) << i;
  // The first eight (a plot's most) differ pairwise in colour and in dash: told apart in
  // grayscale too.
  std::set<std::string> colours, dashes;
  for (std::size_t i = 0; i < kSeriesColourCount; ++i) {
    EXPECT_NE(series_colour(i), "#F0E442");  // no yellow on white
    EXPECT_TRUE(colours.insert(series_colour(i)).second) << i;
    EXPECT_TRUE(dashes.insert(series_dash(i)).second) << i;
  }
  for (std::size_t c = 0; c < kSeriesColourCount; ++c) {
    for (std::size_t d = 0; d < kDashCount; ++d) {
      const auto i = static_cast<std::size_t>(style_index(c, d));
      EXPECT_EQ(series_colour(i), series_colour(c));
      EXPECT_EQ(series_dash(i), series_dash(d));
    }
  }
}

TEST(FigureStyle, NaturalOrderComparesNumbersByValue) {
  EXPECT_TRUE(natural_less("tau=3.16", "tau=10"));
  EXPECT_FALSE(natural_less("tau=10", "tau=3.16"));
  EXPECT_TRUE(natural_less("k=2", "k=10"));
  EXPECT_TRUE(natural_less("kp=-100", "kp=-2"));
  EXPECT_TRUE(natural_less("afc_fixed", "didf"));
  EXPECT_TRUE(natural_less("n=3", "n=3, k=1"));
  EXPECT_FALSE(natural_less("same", "same"));
}

TEST(FigureStyle, LabelsCarryTheSchemaUnits) {
  EXPECT_EQ(axis_label("didf_ex1", "w_d"), "w_d (rad/s)");
  EXPECT_EQ(axis_label("didf_ex1", "l"), "l");  // dimensionless
  EXPECT_EQ(axis_label("no_such_scenario", "w_d"), "w_d");
  EXPECT_EQ(signal_label("pendubot", "theta1"), "theta1 (rad)");
  EXPECT_EQ(signal_label("pendubot", "u"), "u (N m)");
  EXPECT_EQ(signal_label("disturbance", "w_hat"), "w_hat (rad/s)");
  EXPECT_EQ(signal_label("transient", "y"), "y");
  EXPECT_EQ(legend_title(std::string(40, 'x')).size(), kMaxLegendTitle);
}

TEST(FigureStyle, LogspaceAxesAreRecognised) {
  EXPECT_TRUE(log_spaced({0.1, 0.316227766016838, 1.0, 3.16227766016838, 10.0}));
  EXPECT_FALSE(log_spaced({1.0, 2.0, 3.0, 4.0, 20.0}));
  EXPECT_FALSE(log_spaced({1.0, 2.0, 4.0}));    // under a decade
  EXPECT_FALSE(log_spaced({-1.0, 1.0, 10.0}));  // not positive
}

TEST(FigureStyle, AStartUpSpikeDoesNotSetTheRange) {
  std::vector<double> u(1000, 0.0);
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = std::sin(0.01 * static_cast<double>(i));
  u[3] = 4000.0;  // one sample at start-up
  const TraceRange r = trace_range(u);
  EXPECT_TRUE(r.clipped);
  EXPECT_LT(r.high, 2.0);
  EXPECT_GT(r.high, 1.0);
  EXPECT_LT(r.low, -0.9);
  // Without a spike, the whole signal is shown.
  u[3] = std::sin(0.03);
  EXPECT_FALSE(trace_range(u).clipped);
  const TraceRange flat = trace_range(std::vector<double>(10, 3.14));
  EXPECT_LT(flat.low, 3.14);
  EXPECT_GT(flat.high, 3.14);
}

TEST(FigureStyle, TheTimeAxisEndsWhenEveryCurveHasSettled) {
  // 1 - e^{-t} and 1 - e^{-t/2} sampled to t = 40: within 2 % of the range after
  // ln 50 = 3.9 s and 2 ln 50 = 7.8 s.
  std::vector<std::vector<std::vector<double>>> curves(2);
  for (int i = 0; i <= 4000; ++i) {
    const double t = 0.01 * i;
    curves[0].push_back({t, 1.0 - std::exp(-t)});
    curves[1].push_back({t, 1.0 - std::exp(-t / 2.0)});
  }
  EXPECT_NEAR(settled_time(curves), 2.0 * std::log(50.0), 0.02);
}

std::string script_of(const GnuplotFigure& f) {
  const auto dir = std::filesystem::temp_directory_path() / ("ctrlsweep_style_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  (void)render(f, dir.string(), "");
  std::ifstream in(dir / (f.name + ".gp"));
  std::stringstream gp;
  gp << in.rdbuf();
  std::filesystem::remove_all(dir);
  return gp.str();
}

TEST(FigureStyle, ACrowdedFigureBecomesSmallMultiplesOfAtMostEightCurves) {
  GnuplotFigure f;
  f.name = "crowded";
  f.title = "24 series";
  for (int i = 0; i < 24; ++i) f.series.push_back(Series{"series " + std::to_string(i), "lines", {{0.0, 1.0 * i}}, 7, -1});
  const std::string script = script_of(f);
  // Drawn twice (screen, print): three panels of eight, each keying its own series.
  const auto count = [&](const std::string& needle) {
    long n = 0;
    for (auto at = script.find(needle); at != std::string::npos; at = script.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("set multiplot layout 3,1"), 2) << script;
  EXPECT_EQ(count("lw 1.5 title '"), 2 * 24);
  EXPECT_EQ(count("more series"), 0);
  EXPECT_EQ(count("title 'series 0 to series 7'"), 2) << script;
  // Every series its own colour and dash, in every panel and across them.
  const std::string screen = script.substr(0, script.find("set terminal pdfcairo"));
  const std::regex style(R"(lc rgb '(#[0-9A-F]{6})' dt ([^ ]+))");
  std::set<std::string> styles;
  for (auto m = std::sregex_iterator(screen.begin(), screen.end(), style); m != std::sregex_iterator(); ++m) {
    EXPECT_TRUE(styles.insert((*m)[1].str() + (*m)[2].str()).second) << (*m)[0];
  }
  EXPECT_EQ(styles.size(), 24u);
}

// 2 methods x 3 grid values: dash and marker per method, colour per value, and a legend
// of 2 + 3 entries (plus the failures' own) instead of 6.
TEST(FigureStyle, TwoFactorsAreTwoStylesAndTheLegendNamesEachValueOnce) {
  GnuplotFigure f;
  f.name = "factored";
  std::vector<std::pair<std::string, std::string>> factors;
  for (int m = 0; m < 2; ++m) {
    for (int v = 0; v < 3; ++v) {
      f.series.push_back(Series{"s", "linespoints", {{0.0, 1.0 * v}}, 7, -1});
      factors.emplace_back("method " + std::to_string(m), "tau=" + std::to_string(v * 10));
    }
  }
  Series failed{"diverged: 2 point(s)", "points", {{0.0, 9.0}}, 2, -1};
  failed.always_in_legend = true;
  f.series.push_back(failed);
  ASSERT_TRUE(apply_factored_style(f, factors));
  ASSERT_TRUE(f.panels.empty());
  ASSERT_EQ(f.legend.size(), 5u);
  EXPECT_EQ(f.legend[0].title, "method 0");
  EXPECT_EQ(f.legend[2].title, "tau=0");
  EXPECT_EQ(f.legend[3].title, "tau=10");  // natural order
  std::set<std::pair<std::string, std::string>> styles;
  std::set<int> markers;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto index = static_cast<std::size_t>(f.series[i].style_index);
    EXPECT_TRUE(styles.insert({series_colour(index), series_dash(index)}).second) << i;
    // A series' colour is its value's legend colour, its dash its method's.
    EXPECT_EQ(series_colour(index), f.legend[2 + i % 3].colour) << i;
    EXPECT_EQ(series_dash(index), f.legend[i / 3].dash) << i;
    EXPECT_EQ(f.series[i].point_type, f.legend[i / 3].point_type) << i;
    markers.insert(f.series[i].point_type);
  }
  EXPECT_EQ(markers.size(), 2u);
  const std::string script = script_of(f);
  const auto count = [&](const std::string& needle) {
    long n = 0;
    for (auto at = script.find(needle); at != std::string::npos; at = script.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("lw 1.5 notitle"), 2 * 6);
  EXPECT_EQ(count("keyentry with"), 2 * 5);
  EXPECT_NE(script.find("title 'diverged: 2 point(s)'"), std::string::npos) << script;
  // One factor with a single value, or more values than colours: not factored.
  GnuplotFigure one = f;
  std::vector<std::pair<std::string, std::string>> single(6, {"method 0", "tau=1"});
  for (std::size_t i = 0; i < 6; ++i) single[i].second = "tau=" + std::to_string(i);
  one.legend.clear();
  EXPECT_FALSE(apply_factored_style(one, single));
  EXPECT_TRUE(one.legend.empty());
  EXPECT_FALSE(apply_factored_style(one, {}));  // factors do not match the series
}

// 4 methods x 6 values, 24 curves: one panel per method, the values' colours and dashes
// the same in every panel, one legend of the six values.
TEST(FigureStyle, TwoFactorsWithMoreThanEightCurvesAreOnePanelPerFirstValue) {
  GnuplotFigure f;
  f.name = "factored-panels";
  f.extra = {"set yrange [0:10]"};
  std::vector<std::pair<std::string, std::string>> factors;
  for (int m = 0; m < 4; ++m) {
    for (int v = 0; v < 6; ++v) {
      f.series.push_back(Series{"s", "lines", {{0.0, 1.0 * v}}, 7, -1});
      factors.emplace_back("method " + std::to_string(m), "tau=" + std::to_string(v * 10));
    }
  }
  Series failed{"diverged: 2 point(s)", "points", {{0.0, 9.0}}, 2, -1};
  failed.always_in_legend = true;
  f.series.push_back(failed);
  ASSERT_TRUE(apply_factored_style(f, factors));
  ASSERT_EQ(f.panels.size(), 4u);
  EXPECT_TRUE(f.series.empty());
  ASSERT_EQ(f.legend.size(), 6u + 1u);  // the six values, then the failures' own entry
  EXPECT_EQ(f.legend.back().title, "diverged: 2 point(s)");
  for (std::size_t p = 0; p < 4; ++p) {
    const GnuplotFigure& panel = f.panels[p];
    EXPECT_EQ(panel.title, "method " + std::to_string(p));
    ASSERT_EQ(panel.series.size(), 7u);  // the failures' marks in each
    std::set<std::pair<std::string, std::string>> styles;
    for (const Series& s : panel.series) {
      if (s.always_in_legend) continue;
      const auto index = static_cast<std::size_t>(s.style_index);
      EXPECT_TRUE(styles.insert({series_colour(index), series_dash(index)}).second);
    }
    for (std::size_t v = 0; v < 6; ++v) {
      const auto index = static_cast<std::size_t>(panel.series[v + 1].style_index);
      EXPECT_EQ(series_colour(index), f.legend[v].colour);
      EXPECT_EQ(series_dash(index), f.legend[v].dash);
    }
  }
  // The figure's extra commands reach every panel.
  const std::string script = script_of(f);
  long ranges = 0;
  for (auto at = script.find("set yrange [0:10]"); at != std::string::npos; at = script.find("set yrange [0:10]", at + 1)) {
    ++ranges;
  }
  EXPECT_EQ(ranges, 2 * 4);
}

// More values of one numeric key than colours: a sequential ramp in their order, every
// series its own colour, the legend sampling it (first and last included).
TEST(FigureStyle, ManyValuesOfANumericAxisAreARamp) {
  GnuplotFigure f;
  f.name = "ramp";
  std::vector<std::pair<std::string, std::string>> factors;
  for (const char* method : {"cra", "cdm"}) {
    for (int n = 3; n <= 14; ++n) {
      f.series.push_back(Series{"s", "lines", {{0.0, 1.0 * n}}, 7, -1});
      factors.emplace_back(method, "n=" + std::to_string(n));
    }
  }
  ASSERT_TRUE(apply_factored_style(f, factors));
  std::set<std::pair<std::string, std::string>> styles;
  std::set<std::string> colours;
  for (const Series& s : f.series) {
    EXPECT_TRUE(styles.insert({s.colour, series_dash(static_cast<std::size_t>(s.style_index))}).second) << s.colour;
    colours.insert(s.colour);
  }
  EXPECT_EQ(colours.size(), 12u);
  EXPECT_EQ(f.series[0].colour, ramp_colour(0.0));   // n=3: the dark end
  EXPECT_EQ(f.series[11].colour, ramp_colour(1.0));  // n=14: the light end
  EXPECT_EQ(f.series[12].colour, f.series[0].colour);  // the same n, the same colour for the other design
  ASSERT_EQ(f.legend.size(), 2u + 6u);  // at most eight entries: the ramp sampled at six values
  EXPECT_EQ(f.legend[0].title, "cdm");  // natural order
  EXPECT_EQ(f.legend[2].title, "n=3");
  EXPECT_EQ(f.legend.back().title, "n=14");
  EXPECT_EQ(f.legend.back().colour, ramp_colour(1.0));
  EXPECT_NE(ramp_colour(1.0), "#FDE725");  // no yellow on white
  // Text values that are not numbers of one key: more than the colours, not factored.
  for (auto& [first, second] : factors) second = "base=b" + second.substr(2);
  GnuplotFigure g = f;
  g.legend.clear();
  EXPECT_FALSE(apply_factored_style(g, factors));
}

TEST(FigureStyle, LabelsKeepOnlyTheParametersAMethodReads) {
  const std::vector<std::string> keys = {"w_d", "kp", "kq", "l", "tau_a"};
  EXPECT_EQ(keys_used_by("didf_ex1", "none", keys), (std::vector<std::string>{"w_d"}));
  EXPECT_EQ(keys_used_by("didf_ex1", "didf", keys), (std::vector<std::string>{"w_d", "kp", "kq", "l"}));
  EXPECT_EQ(keys_used_by("didf_ex2", "afc_fixed", keys), (std::vector<std::string>{"w_d", "tau_a"}));
  EXPECT_EQ(keys_used_by("transient", "cdm", {"alpha", "tau", "order"}), (std::vector<std::string>{"tau", "order"}));
  EXPECT_EQ(keys_used_by("no_such_scenario", "none", keys), keys);
}

}  // namespace
}  // namespace ctrlsweep::reports
