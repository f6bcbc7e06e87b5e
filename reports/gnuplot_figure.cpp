#include "reports/gnuplot_figure.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

namespace ctrlsweep::reports {
namespace {

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
  return fmt::format("{:.10g}", x);
}

}  // namespace

std::string figure_stem(const std::string& sweep, const std::string& what) {
  std::string s = sweep + "-" + what;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return s;
}

std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  const std::string all = path;
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = all.find(':', start);
    const std::string dir = all.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / "gnuplot";
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

RenderedFigure render(const GnuplotFigure& f, const std::string& directory, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  RenderedFigure out{f.name, "", "", f.caption, f.title};
  const fs::path dat = fs::path(directory) / (f.name + ".dat");
  const fs::path gp = fs::path(directory) / (f.name + ".gp");
  {
    std::ofstream d(dat);
    for (std::size_t s = 0; s < f.series.size(); ++s) {
      d << "# " << f.series[s].title << "\n";
      double previous_x = NAN;
      for (const auto& row : f.series[s].rows) {
        // An image block needs a blank line between scan lines (each new x).
        if (f.series[s].style == "image" && !std::isnan(previous_x) && row[0] != previous_x) d << "\n";
        previous_x = row[0];
        for (std::size_t c = 0; c < row.size(); ++c) d << (c ? " " : "") << number(row[c]);
        d << "\n";
      }
      if (f.series[s].rows.empty()) d << "NaN NaN\n";  // gnuplot needs one row per block
      d << "\n\n";
    }
  }
  {
    std::ofstream g(gp);
    g << "# " << f.title << "\n# Data: " << dat.filename().string() << " (one block per series, in plot order)\n";
    g << "set terminal svg size 760,480 dynamic enhanced font 'Helvetica,12' background rgb 'white'\n";
    g << "set output " << quoted(f.name + ".svg") << "\n";
    g << "set title " << quoted(f.title) << " noenhanced\n";
    g << "set xlabel " << quoted(f.xlabel) << " noenhanced\nset ylabel " << quoted(f.ylabel) << " noenhanced\n";
    g << "set grid\nset key outside right top noenhanced\n";
    if (f.log_x) g << "set logscale x\n";
    if (f.log_y) g << "set logscale y\n";
    if (f.equal_axes) g << "set size ratio -1\n";
    for (const auto& e : f.extra) g << e << "\n";
    const std::string data = quoted(dat.filename().string());
    bool image = false;
    for (const auto& s : f.series) image |= s.style == "image";
    if (image) g << "set cblabel " << quoted(f.zlabel) << " noenhanced\nset palette rgb 33,13,10\n";
    g << "plot ";
    for (std::size_t s = 0; s < f.series.size(); ++s) {
      const Series& series = f.series[s];
      g << (s ? ", \\\n     " : "") << data << " index " << s;
      if (series.style == "image") {
        g << " using 1:2:3 with image title " << quoted(series.title);
      } else {
        g << " using 1:2 with " << series.style;
        if (series.style != "lines") g << " pt " << series.point_type << " ps 0.6";
        g << " lw 1.5 title " << quoted(series.title);
      }
    }
    g << "\n";
  }
  if (gnuplot.empty()) {
    out.reason = "gnuplot is not installed (scripts/install_deps.sh installs gnuplot-nox); the .dat and .gp "
                 "files are written";
    return out;
  }
  const std::string command = fmt::format("cd {} && {} {} > {} 2>&1", quoted(directory), quoted(gnuplot),
                                          quoted(gp.filename().string()), quoted(f.name + ".log"));
  const int status = std::system(command.c_str());
  const fs::path svg = fs::path(directory) / (f.name + ".svg");
  if (status != 0 || !fs::exists(svg) || fs::file_size(svg) == 0) {
    out.reason = fmt::format("gnuplot failed on {} (see {}.log)", gp.filename().string(), f.name);
    return out;
  }
  fs::remove(fs::path(directory) / (f.name + ".log"));
  out.svg = svg.filename().string();
  return out;
}

}  // namespace ctrlsweep::reports
