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
  std::set<std::pair<std::string, int>> seen;
  for (std::size_t i = 0; i < 35; ++i) EXPECT_TRUE(seen.insert({series_colour(i), series_dash(i)}).second) << i;
  for (std::size_t i = 0; i < kSeriesColourCount; ++i) {
    EXPECT_NE(series_colour(i), "#F0E442");  // no yellow on white
    EXPECT_EQ(series_dash(i), 1);            // the first cycle is solid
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

TEST(FigureStyle, ACrowdedLegendIsCappedAndSummarised) {
  GnuplotFigure f;
  f.name = "crowded";
  f.title = "24 series";
  for (int i = 0; i < 24; ++i) f.series.push_back(Series{"series " + std::to_string(i), "lines", {{0.0, 1.0 * i}}, 7, -1});
  const auto dir = std::filesystem::temp_directory_path() / ("ctrlsweep_style_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  (void)render(f, dir.string(), "");
  std::ifstream in(dir / "crowded.gp");
  std::stringstream gp;
  gp << in.rdbuf();
  const std::string script = gp.str();
  std::filesystem::remove_all(dir);
  const std::regex titled(R"(lw 1\.5 title ')"), untitled(R"(lw 1\.5 notitle)");
  const auto count = [&](const std::regex& r) {
    return std::distance(std::sregex_iterator(script.begin(), script.end(), r), std::sregex_iterator());
  };
  EXPECT_EQ(count(titled), static_cast<long>(kMaxLegendEntries - 1));
  EXPECT_EQ(count(untitled), static_cast<long>(24 - (kMaxLegendEntries - 1)));
  EXPECT_NE(script.find("keyentry with lines lc rgb 'white' title '+ 15 more series"), std::string::npos) << script;
  // Every series its own colour and dash.
  const std::regex style(R"(lc rgb '(#[0-9A-F]{6})' dt (\d))");
  std::set<std::string> styles;
  for (auto m = std::sregex_iterator(script.begin(), script.end(), style); m != std::sregex_iterator(); ++m) {
    if ((*m)[1] == "#FFFFFF") continue;
    EXPECT_TRUE(styles.insert((*m)[1].str() + (*m)[2].str()).second) << (*m)[0];
  }
  EXPECT_EQ(styles.size(), 24u);
}

}  // namespace
}  // namespace ctrlsweep::reports
