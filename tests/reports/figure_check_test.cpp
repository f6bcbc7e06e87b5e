#include "reports/figure_check.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "reports/gnuplot_figure.hpp"
#include "reports/report_writer.hpp"
#include "sweeps/sweep_runner.hpp"

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

class FigureCheckTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ctrlsweep_figure_check_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The problems of one figure rendered from `f` (with gnuplot, so the SVG is checked too).
  std::vector<FigureProblem> problems_of(const GnuplotFigure& f) {
    const RenderedFigure r = render(f, dir_.string(), find_gnuplot());
    EXPECT_FALSE(r.svg.empty()) << r.reason;
    return check_figure(dir_ / (f.name + ".gp"));
  }
  static std::string rules(const std::vector<FigureProblem>& problems) {
    std::string all;
    for (const FigureProblem& p : problems) all += p.rule + ": " + p.detail + "\n";
    return all;
  }
  static bool has(const std::vector<FigureProblem>& problems, const std::string& rule) {
    for (const FigureProblem& p : problems) {
      if (p.rule == rule) return true;
    }
    return false;
  }

  fs::path dir_;
};

GnuplotFigure good_figure(const std::string& name) {
  GnuplotFigure f;
  f.name = name;
  f.title = "Output y(t)";
  f.xlabel = "t (s)";
  f.ylabel = "y";
  for (int i = 0; i < 3; ++i) {
    Series s{"k=" + std::to_string(i), "lines", {}, 7, -1};
    for (int t = 0; t <= 10; ++t) s.rows.push_back({0.1 * t, 1.0 - std::exp(-t * (i + 1.0))});
    f.series.push_back(s);
  }
  return f;
}

TEST_F(FigureCheckTest, AFigureOfTheConventionsPasses) {
  const auto problems = problems_of(good_figure("good"));
  EXPECT_TRUE(problems.empty()) << rules(problems);
}

// A figure made to break each rule, one at a time: the check names that rule.
TEST_F(FigureCheckTest, EachRuleFailsOnAFigureThatBreaksIt) {
  {  // A grid drawn white on white (the pole maps' arcs, once).
    GnuplotFigure f = good_figure("white");
    f.extra.push_back("set object circle at 0.5,0.5 size 0.2 fs empty border lc rgb '#FFFFFF'");
    EXPECT_TRUE(has(problems_of(f), "white-stroke")) << rules(problems_of(f));
  }
  {  // Two series in one colour and dash.
    GnuplotFigure f = good_figure("same");
    f.series[1].style_index = 0;
    EXPECT_TRUE(has(problems_of(f), "same-style")) << rules(problems_of(f));
  }
  {  // Data the ranges cut, undeclared; declared, it passes.
    GnuplotFigure f = good_figure("outside");
    f.extra.push_back("set yrange [0:0.5]");
    EXPECT_TRUE(has(problems_of(f), "outside-range")) << rules(problems_of(f));
    f.clipped = "a zoom on the start";
    EXPECT_FALSE(has(problems_of(f), "outside-range")) << rules(problems_of(f));
    // Not positive on a log axis: dropped by gnuplot, so outside too.
    GnuplotFigure g = good_figure("log");
    g.log_y = true;
    EXPECT_TRUE(has(problems_of(g), "outside-range")) << rules(problems_of(g));  // y(0) = 0
  }
  {  // Nine labelled series in one key (a figure's own legend of nine entries).
    GnuplotFigure f = good_figure("crowded");
    for (int i = 0; i < 9; ++i) f.legend.push_back({"entry " + std::to_string(i), "#000000", std::to_string(1 + i % 5), i});
    EXPECT_TRUE(has(problems_of(f), "crowded")) << rules(problems_of(f));
  }
  {  // An axis naming a quantity with a unit, without it.
    GnuplotFigure f = good_figure("unit");
    f.xlabel = "t";
    EXPECT_TRUE(has(problems_of(f), "no-unit")) << rules(problems_of(f));
    f.xlabel = "w_d";  // a scenario parameter in rad/s
    EXPECT_TRUE(has(problems_of(f), "no-unit")) << rules(problems_of(f));
    f.xlabel = "w_d (rad/s)";
    EXPECT_FALSE(has(problems_of(f), "no-unit")) << rules(problems_of(f));
  }
}

// The specs the README's main job runs (scripts/run_demo.sh), read from the script itself.
std::vector<std::string> demo_specs() {
  std::ifstream in(fs::path(CTRLSWEEP_SOURCE_DIR) / "scripts" / "run_demo.sh");
  std::stringstream text;
  text << in.rdbuf();
  const std::string script = text.str();
  const std::size_t start = script.find("for spec in "), end = script.find("; do", start);
  std::string list = script.substr(start + 12, end - start - 12);
  std::vector<std::string> specs;
  std::istringstream words(list);
  for (std::string w; words >> w;) {
    if (w != "\\") specs.push_back(w);
  }
  return specs;
}

// Every figure of the demo report, and of the DIDF Example 2 l study, passes.
TEST_F(FigureCheckTest, TheDemoReportAndTheLStudyPass) {
  std::vector<std::string> specs = demo_specs();
  ASSERT_GE(specs.size(), 9u);
  specs.push_back("didf_ex2_l_study");
  const std::string db = (dir_ / "demo.db").string();
  RunOptions options;
  options.threads = 2;
  for (const std::string& spec : specs) {
    run_sweep(load_sweep_spec((fs::path(CTRLSWEEP_SOURCE_DIR) / "sweeps" / "specs" / (spec + ".toml")).string()), db, options);
  }
  ReportOptions report;
  report.database = db;
  report.directory = (dir_ / "report").string();
  const ReportSummary summary = write_report(report);
  ASSERT_EQ(summary.figures_missing, 0);
  ASSERT_GT(summary.figures, 80);
  const auto problems = check_figures(dir_ / "report" / "figures");
  EXPECT_TRUE(problems.empty()) << problems.size() << " problem(s):\n" << [&] {
    std::string all;
    for (const FigureProblem& p : problems) all += p.figure + ": " + p.rule + ": " + p.detail + "\n";
    return all;
  }();
  // The page's ids: unique (65 inline SVGs once repeated gnuplot's), every in-page link
  // resolving to one.
  std::ifstream in(dir_ / "report" / "index.html");
  std::stringstream page;
  page << in.rdbuf();
  const std::string html = page.str();
  std::set<std::string> ids;
  const std::regex id(R"re(\bid=["']([^"']*)["'])re"), link(R"re(href=["']#([^"']*)["'])re");
  for (auto m = std::sregex_iterator(html.begin(), html.end(), id); m != std::sregex_iterator(); ++m) {
    EXPECT_TRUE(ids.insert((*m)[1]).second) << "id used twice: " << (*m)[1];
    EXPECT_EQ((*m)[1].str().find_first_of(" \t\n"), std::string::npos) << "id with white space: " << (*m)[1];
  }
  EXPECT_GT(ids.size(), 1000u);  // the figures' own, prefixed
  for (auto m = std::sregex_iterator(html.begin(), html.end(), link); m != std::sregex_iterator(); ++m) {
    EXPECT_TRUE(ids.contains((*m)[1])) << "link to no id: #" << (*m)[1];
  }
  // A PDF beside every SVG.
  for (const auto& entry : fs::directory_iterator(dir_ / "report" / "figures")) {
    if (entry.path().extension() == ".svg") {
      EXPECT_TRUE(fs::exists(fs::path(entry.path()).replace_extension(".pdf"))) << entry.path();
    }
  }
}

}  // namespace
}  // namespace ctrlsweep::reports
