#include "reports/gnuplot_figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include <fmt/format.h>

#include "reports/figure_style.hpp"
#include "reports/output_file.hpp"
#include "reports/text_encoding.hpp"

namespace ctrlsweep::reports {
namespace {

// Runs `gnuplot SCRIPT` in `directory` with its output in LOG there; no shell is
// involved, so no character of a path or program name is ever interpreted. Returns the
// exit status (-1 when it could not be started or did not exit normally).
int run_gnuplot(const std::string& gnuplot, const std::string& directory, const std::string& script,
                const std::string& log) {
  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return -1;
  int status = -1;
  if (posix_spawn_file_actions_addchdir_np(&actions, directory.c_str()) == 0 &&
      posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0) == 0 &&
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644) == 0 &&
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO) == 0) {
    std::string program = gnuplot, argument = script;
    char* argv[] = {program.data(), argument.data(), nullptr};
    pid_t pid = 0;
    if (posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv, environ) == 0) {
      int wait_status = 0;
      while (waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
      }
      status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
    }
  }
  posix_spawn_file_actions_destroy(&actions);
  return status;
}

std::string number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "Inf" : "-Inf";
  return fmt::format("{:.10g}", x);
}

// A figure's own legend entries as keyentries of the plot command being written.
void write_legend_entries(std::ostream& g, const std::vector<LegendEntry>& legend) {
  for (const LegendEntry& e : legend) {
    g << ", \\\n     keyentry with " << (e.point_type ? "linespoints" : "lines") << " lc rgb '" << e.colour << "' dt "
      << e.dash;
    if (e.point_type) g << " pt " << e.point_type << " ps " << point_size(e.point_type);
    g << " lw 1.5 title " << gnuplot_string(legend_title(e.title));
  }
}

// One plot command with its settings: title, labels, key, scales, the extra commands,
// then each series (data blocks from `first_block` on) in its colour and dash
// (figure_style.hpp); beyond the legend's capacity the rest are drawn untitled and
// summarised in one entry, or the figure's own legend is listed instead.
void write_plot(std::ostream& g, const GnuplotFigure& f, const std::string& data, std::size_t first_block) {
  g << "set title " << gnuplot_string(f.title) << " noenhanced\n";
  g << "set xlabel " << gnuplot_string(f.xlabel) << " noenhanced\nset ylabel " << gnuplot_string(f.ylabel) << " noenhanced\n";
  // Beside the plot, unless the titles are long enough to take more than half the width
  // there (gnuplot reserves ~8.4 px a character at 12 pt): then below, as for equal axes.
  std::size_t longest = 0;
  for (const Series& s : f.series) {
    if (f.legend.empty() || s.always_in_legend) longest = std::max(longest, legend_title(s.title).size());
  }
  for (const LegendEntry& e : f.legend) longest = std::max(longest, legend_title(e.title).size());
  constexpr std::size_t kMaxTitleBeside = 28;
  g << (f.equal_axes ? "set key below horizontal Left reverse noenhanced samplen 3 maxcols 3\n"
        : longest > kMaxTitleBeside ? "set key below horizontal Left reverse noenhanced samplen 3 maxcols 2\n"
                                    : "set key outside right top vertical Left reverse noenhanced samplen 3\n");
  if (f.log_x) g << "set logscale x\n";
  if (f.log_y) g << "set logscale y\n";
  if (f.equal_axes) g << "set size ratio -1\n";
  for (const auto& e : f.extra) g << e << "\n";
  bool image = false;
  for (const auto& s : f.series) image |= s.style == "image" || s.style == "cells";
  // A perceptual palette (viridis' control points), its label clear of the tick labels.
  if (image) {
    g << "set cblabel " << gnuplot_string(f.zlabel) << " noenhanced offset char 1.5,0\n"
      << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";
  }
  std::size_t titled = 0, always = 0;
  for (const auto& s : f.series) {
    titled += s.style != "image" && s.style != "cells";
    always += s.style != "image" && s.style != "cells" && s.always_in_legend;
  }
  const bool own_legend = !f.legend.empty();
  const bool capped = !own_legend && titled > kMaxLegendEntries;
  const std::size_t room = kMaxLegendEntries - 1 > always ? kMaxLegendEntries - 1 - always : 0;
  std::size_t listed = 0;
  g << "plot ";
  std::size_t line = 0;
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    const Series& series = f.series[s];
    g << (s ? ", \\\n     " : "") << data << " index " << first_block + s;
    if (series.style == "image") {
      g << " using 1:2:3 with image title " << gnuplot_string(series.title);
      continue;
    }
    if (series.style == "cells") {  // x y z x_lo x_hi y_lo y_hi: one filled box per grid point
      g << " using 1:2:4:5:6:7:3 with boxxyerror fs solid 1.0 noborder lc palette notitle";
      continue;
    }
    const std::size_t k = series.style_index >= 0 ? static_cast<std::size_t>(series.style_index) : line;
    g << " using 1:2 with " << series.style << " lc rgb '" << (series.colour.empty() ? series_colour(k) : series.colour)
      << "' dt " << series_dash(k);
    if (series.style != "lines") g << " pt " << series.point_type << " ps " << point_size(series.point_type);
    g << " lw 1.5 ";
    if ((own_legend || capped) && !series.always_in_legend && (own_legend || listed >= room)) {
      g << "notitle";
    } else {
      g << "title " << gnuplot_string(legend_title(series.title));
      listed += !series.always_in_legend;
    }
    ++line;
  }
  write_legend_entries(g, f.legend);
  if (capped) {
    g << ", \\\n     keyentry with lines lc rgb 'white' title "
      << gnuplot_string(fmt::format("+ {} more series (in the .dat)", titled - always - listed));
  }
  g << "\n";
}

}  // namespace

std::string file_stem(std::string_view text) {
  std::string stem(text);
  for (char& c : stem) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  if (stem.size() > kMaxFileStemLength) {
    // Cut, with a hash of the whole text so that stems of long texts stay distinct.
    std::uint64_t hash = 14695981039346656037ull;  // FNV-1a
    for (const char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    stem = fmt::format("{}-{:016x}", stem.substr(0, kMaxFileStemLength - 17), hash);
  }
  return stem;
}

std::string figure_stem(const std::string& sweep, const std::string& what) { return file_stem(sweep + "-" + what); }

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
  // A figure of small multiples plots its panels in turn; every panel's series are
  // blocks of the one .dat, in order.
  std::vector<const GnuplotFigure*> plots;
  if (f.panels.empty()) {
    plots.push_back(&f);
  } else {
    for (const GnuplotFigure& panel : f.panels) plots.push_back(&panel);
  }
  // Small multiples: two panels a row, 300 px each, under the title and the figure's
  // legend (three entries a row, a band of its own).
  const std::size_t columns = std::min<std::size_t>(2, plots.size()), rows = (plots.size() + columns - 1) / columns;
  const std::size_t legend_rows = f.panels.empty() ? 0 : (f.legend.size() + 2) / 3;
  const double height = 75.0 + 300.0 * static_cast<double>(rows) + 20.0 * static_cast<double>(legend_rows);
  std::vector<GnuplotFigure> panels = f.panels;
  if (!panels.empty()) {
    for (GnuplotFigure& p : panels) p.extra.push_back("unset key");
    plots.clear();
    for (const GnuplotFigure& p : panels) plots.push_back(&p);
  }
  {
    OutputFile file(dat);
    std::ostream& d = file.stream();
    for (const GnuplotFigure* plot : plots) {
      for (const Series& series : plot->series) {
        d << "# " << printable_text(series.title) << "\n";
        double previous_x = NAN;
        for (const auto& row : series.rows) {
          // An image block needs a blank line between scan lines (each new x).
          if (series.style == "image" && !std::isnan(previous_x) && row[0] != previous_x) d << "\n";
          previous_x = row[0];
          for (std::size_t c = 0; c < row.size(); ++c) d << (c ? " " : "") << number(row[c]);
          d << "\n";
        }
        if (series.rows.empty()) d << "NaN NaN\n";  // gnuplot needs one row per block
        d << "\n\n";
      }
    }
    file.commit();
  }
  {
    OutputFile file(gp);
    std::ostream& g = file.stream();
    g << "# " << printable_text(f.title) << "\n# Data: " << dat.filename().string() << " (one block per series, in plot order)\n";
    // Wide enough that the plot keeps most of the width beside an outside legend; an
    // equal-axes figure (s-plane, Nyquist) is square with its legend below.
    g << "set terminal svg size "
      << (f.panels.empty() ? (f.equal_axes ? "680,640" : "860,480") : fmt::format("860,{:.0f}", height))
      << " dynamic enhanced font 'Helvetica,12' background rgb 'white'\n";
    g << "set output " << gnuplot_string(f.name + ".svg") << "\n";
    g << "set grid lc rgb '#dddddd'\n";
    if (!f.panels.empty()) {
      // Margins in screen fractions: room for the tick and axis labels, and at the top for
      // the title and the legend; spacing for each panel's title and x label.
      g << fmt::format("set multiplot layout {},{} title {} noenhanced margins 0.08,0.97,{:.4f},{:.4f} spacing 0.1,{:.4f}\n",
                       rows, columns, gnuplot_string(f.title), 50.0 / height,
                       1.0 - (65.0 + 20.0 * static_cast<double>(legend_rows)) / height, 95.0 / height);
    }
    std::size_t first_block = 0;
    for (const GnuplotFigure* plot : plots) {
      if (!f.panels.empty()) {  // what one panel set must not carry into the next
        g << "unset label\nunset arrow\nunset object\nunset logscale\nset autoscale\n";
      }
      write_plot(g, *plot, gnuplot_string(dat.filename().string()), first_block);
      first_block += plot->series.size();
    }
    if (!f.panels.empty() && !f.legend.empty()) {
      // The legend as a plot of its own over the band below the title: no axes, only keys.
      g << fmt::format("set origin 0,{:.4f}\nset size 1,{:.4f}\n", 1.0 - (30.0 + 20.0 * static_cast<double>(legend_rows)) / height,
                       20.0 * static_cast<double>(legend_rows) / height)
        << "unset border\nunset tics\nunset grid\nunset title\nunset xlabel\nunset ylabel\nunset label\nunset arrow\n"
           "unset object\nunset logscale\nset margins 0,0,0,0\nset xrange [0:1]\nset yrange [0:1]\n"
           "set key inside center center horizontal maxcols 3 Left reverse noenhanced samplen 3\nplot NaN notitle";
      write_legend_entries(g, f.legend);
      g << "\n";
    }
    if (!f.panels.empty()) g << "unset multiplot\n";
    file.commit();
  }
  if (gnuplot.empty()) {
    out.reason = "gnuplot is not installed (scripts/install_deps.sh installs gnuplot-nox); the .dat and .gp "
                 "files are written";
    return out;
  }
  const int status = run_gnuplot(gnuplot, directory, gp.filename().string(), f.name + ".log");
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
