// GnuplotFigure: a figure's text cannot become a gnuplot command, and long names give
// bounded, distinct file names.
#include "reports/gnuplot_figure.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(GnuplotFigure, TextFromAResultsFileCannotRunCommands) {
  const fs::path dir = fs::temp_directory_path() / "ctrlsweep_test_gnuplot_injection";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string marker = (dir / "pwned").string();
  const std::string hostile = "x\nsystem(\"touch " + marker + "\")\n# `touch " + marker + "` ' . system('touch " +
                              marker + "') . '";
  GnuplotFigure f;
  f.name = "figure";
  f.title = hostile;
  f.xlabel = hostile;
  f.ylabel = hostile;
  f.caption = hostile;
  f.series.push_back({hostile, "lines", {{0, 1}, {1, 2}}});
  const RenderedFigure r = render(f, dir.string(), find_gnuplot());
  EXPECT_FALSE(fs::exists(marker));
  const std::string script = read(dir / "figure.gp");
  // Every text stays on its own command line: no line of the script starts with system.
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) EXPECT_NE(line.rfind("system", 0), 0u) << line;
  if (!find_gnuplot().empty()) {
    EXPECT_FALSE(r.svg.empty()) << r.reason;
  }
  fs::remove_all(dir);
}

TEST(GnuplotFigure, FileStemsAreBoundedSafeAndDistinct) {
  EXPECT_EQ(file_stem("didf-ex1.frequency"), "didf-ex1_frequency");
  EXPECT_EQ(file_stem("../../etc/passwd"), "______etc_passwd");
  const std::string a(300, 'n'), b = std::string(299, 'n') + "m";
  EXPECT_EQ(file_stem(a).size(), kMaxFileStemLength);
  EXPECT_NE(file_stem(a), file_stem(b));
  EXPECT_EQ(file_stem(a), file_stem(a));
}

}  // namespace
}  // namespace ctrlsweep::reports
