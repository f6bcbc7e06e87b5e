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

#include "engine/common/input_error.hpp"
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

// Where a figure goes: the screen (SVG, 12 pt text on an 860 px canvas) or print
// (PDF, 8 pt text, one journal column of 8.5 cm, or two for small multiples).
enum class Medium { kScreen, kPrint };

// A figure's own legend entries as keyentries of the plot command being written.
void write_legend_entries(std::ostream& g, const std::vector<LegendEntry>& legend) {
  for (const LegendEntry& e : legend) {
    g << ", \\\n     keyentry with " << (e.point_type ? "linespoints" : "lines") << " lc rgb '" << e.colour << "' dt "
      << e.dash;
    if (e.point_type) g << " pt " << e.point_type << " ps " << point_size(e.point_type);
    g << " lw 1.5 title " << gnuplot_enhanced_string(legend_title(e.title));
  }
}

bool is_curve(const Series& s) { return s.style != "image" && s.style != "cells"; }

// The key of a plot: how many entries, the longest title, and the columns it is laid out
// in below the plot (three short titles a row, else one a row: in a column's width
// longer ones do not fit two abreast).
struct KeyShape {
  std::size_t entries = 0, longest = 0, columns = 1;
  std::size_t rows() const { return (entries + columns - 1) / columns; }
};
KeyShape key_shape(const GnuplotFigure& f) {
  KeyShape k;
  for (const Series& s : f.series) {
    if (!is_curve(s) || (!f.legend.empty() && !s.always_in_legend)) continue;
    ++k.entries;
    k.longest = std::max(k.longest, legend_title(s.title).size());
  }
  for (const LegendEntry& e : f.legend) ++k.entries, k.longest = std::max(k.longest, legend_title(e.title).size());
  k.columns = f.equal_axes || k.longest <= 12 ? 3 : 2;
  return k;
}

// A title for `medium`: in print a long one is broken before its last parenthesis (a
// column holds about 45 characters of 8 pt text).
std::string title_text(const std::string& title, Medium medium) {
  const std::size_t paren = title.rfind(" (");
  if (medium == Medium::kScreen || title.size() <= 45 || paren == std::string::npos || paren == 0) {
    return gnuplot_enhanced_string(title);
  }
  return gnuplot_enhanced_string(title.substr(0, paren)) + ".\"\\n\"." + gnuplot_enhanced_string(title.substr(paren + 1));
}

// One plot command with its settings: title, labels, key, scales, the extra commands,
// then each series (data blocks from `first_block` on) in its colour and dash
// (figure_style.hpp), or the figure's own legend listed instead of the series' titles.
// `panel`: a panel under its figure's legend (f.legend is the figure's, listed there).
void write_plot(std::ostream& g, const GnuplotFigure& f, const std::string& data, std::size_t first_block, Medium medium,
                bool panel) {
  g << "set title " << title_text(f.title, medium) << "\n";
  g << "set xlabel " << gnuplot_enhanced_string(f.xlabel) << "\nset ylabel " << gnuplot_enhanced_string(f.ylabel) << "\n";
  // Beside the plot on the screen, unless the titles are long enough to take more than
  // half the width there (gnuplot reserves ~8.4 px a character at 12 pt): then below, as
  // for equal axes and always in print (a column has no width to spare).
  const KeyShape key = key_shape(f);
  constexpr std::size_t kMaxTitleBeside = 28;
  const bool below = f.equal_axes || key.longest > kMaxTitleBeside || medium == Medium::kPrint;
  const std::size_t columns = medium == Medium::kPrint && key.longest > 10 ? 1 : key.columns;
  g << (below ? fmt::format("set key below horizontal Left reverse samplen 3 maxcols {}\n", columns)
              : std::string("set key outside right top vertical Left reverse samplen 3\n"));
  if (f.log_x) g << "set logscale x\n";
  if (f.log_y) g << "set logscale y\n";
  if (f.equal_axes) g << "set size ratio -1\n";
  for (const auto& e : f.extra) g << e << "\n";
  bool image = false;
  for (const auto& s : f.series) image |= !is_curve(s);
  // A perceptual palette (viridis' control points), its label clear of the tick labels.
  if (image) {
    g << "set cblabel " << gnuplot_enhanced_string(f.zlabel) << " offset char 1.5,0\n"
      << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";
  }
  const bool own_legend = !f.legend.empty();
  if (!f.clipped.empty()) g << "# clipped: " << printable_text(f.clipped) << "\n";
  g << "plot ";
  std::size_t line = 0;
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    const Series& series = f.series[s];
    g << (s ? ", \\\n     " : "") << data << " index " << first_block + s;
    if (series.style == "image") {
      g << " using 1:2:3 with image title " << gnuplot_enhanced_string(series.title);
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
    if ((own_legend && !series.always_in_legend) || panel) {
      g << "notitle";
    } else {
      g << "title " << gnuplot_enhanced_string(legend_title(series.title));
    }
    ++line;
  }
  if (!panel) write_legend_entries(g, f.legend);
  g << "\n";
}

// More than kMaxCurvesPerPanel curves in one plot, not coloured by a ramp: small
// multiples of consecutive series, at most that many each (balanced), each series keeping
// the colour and dash of its place in the whole, the failures' marks in every panel.
GnuplotFigure with_small_multiples(const GnuplotFigure& f) {
  std::vector<const Series*> curves, always;
  bool ramp = false;
  for (const Series& s : f.series) {
    if (!is_curve(s)) return f;
    (s.always_in_legend ? always : curves).push_back(&s);
    ramp |= !s.colour.empty();
  }
  if (!f.panels.empty() || ramp || curves.size() + always.size() <= kMaxCurvesPerPanel) return f;
  const std::size_t room = kMaxCurvesPerPanel - std::min(always.size(), kMaxCurvesPerPanel - 1);
  const std::size_t count = (curves.size() + room - 1) / room;
  GnuplotFigure out = f;
  out.series.clear();
  out.panel_columns = 1;
  std::size_t next = 0, line = 0;
  for (std::size_t p = 0; p < count; ++p) {
    GnuplotFigure panel = f;
    panel.series.clear();
    panel.legend.clear();
    panel.extra.clear();  // the figure's, applied to every panel
    const std::size_t size = (curves.size() - next + (count - p) - 1) / (count - p);
    for (std::size_t i = 0; i < size; ++i, ++next) {
      Series s = *curves[next];
      if (s.style_index < 0) s.style_index = static_cast<int>(line);
      ++line;
      panel.series.push_back(std::move(s));
    }
    panel.title = fmt::format("{} to {}", legend_title(panel.series.front().title), legend_title(panel.series.back().title));
    for (const Series* s : always) panel.series.push_back(*s);
    out.panels.push_back(std::move(panel));
  }
  // The series' own style indices for the failures too, so they keep their look.
  return out;
}

// The commands that draw the figure on `medium`'s terminal into `output`.
void write_figure(std::ostream& g, const GnuplotFigure& f, const std::string& data, const std::string& output,
                  Medium medium) {
  std::vector<const GnuplotFigure*> plots;
  if (f.panels.empty()) {
    plots.push_back(&f);
  } else {
    for (const GnuplotFigure& panel : f.panels) plots.push_back(&panel);
  }
  // Small multiples: `panel_columns` panels a row under the title and the figure's legend
  // (three entries a row, a band of its own). Lengths in the terminal's units: px on the
  // screen (12 pt text), pt in print (8 pt text; 8.5 cm is 241 pt).
  const std::size_t columns = std::max<std::size_t>(1, std::min(f.panel_columns, plots.size()));
  const std::size_t rows = (plots.size() + columns - 1) / columns;
  const auto legend_rows = static_cast<double>(f.panels.empty() ? 0 : (f.legend.size() + 2) / 3);
  struct Layout {
    double width, panel, top, legend_row, bottom, spacing, title, legend_top;
  };
  // In print a long title takes two lines (title_text): 10 pt more at the top.
  const double broken = medium == Medium::kPrint && title_text(f.title, medium).find("\\n") != std::string::npos ? 10.0 : 0.0;
  const Layout layout = medium == Medium::kScreen
                            ? Layout{860, 300, 75, 20, 50, 95, 65, 30}
                            : Layout{columns == 1 ? 241.0 : 482.0, 135, 52 + broken, 14, 40, 63, 43 + broken, 20 + broken};
  const double height = layout.top + layout.panel * static_cast<double>(rows) + layout.legend_row * legend_rows;
  std::vector<GnuplotFigure> panels = f.panels;
  if (!panels.empty()) {
    // Without a figure legend each panel keys its own series (inside, in a box: the
    // panels have no room beside them).
    for (GnuplotFigure& p : panels) {
      p.extra.insert(p.extra.begin(), f.extra.begin(), f.extra.end());
      if (p.clipped.empty()) p.clipped = f.clipped;
      p.extra.push_back(f.legend.empty() ? "set key inside top right vertical Left reverse samplen 3 opaque font ',9'"
                                         : "unset key");
      // Under the figure's legend the panel's curves are named there, not here.
      if (!f.legend.empty()) p.legend = f.legend;
    }
    plots.clear();
    for (const GnuplotFigure& p : panels) plots.push_back(&p);
  }
  g << "reset\nset encoding utf8\n";
  if (medium == Medium::kScreen) {
    g << "set terminal svg size "
      << (f.panels.empty() ? (f.equal_axes ? "680,640" : "860,480") : fmt::format("860,{:.0f}", height))
      << " dynamic enhanced font 'Helvetica,12' background rgb 'white'\n";
  } else {
    // A single plot: 6 cm for the plot and its labels (8.5 cm square with equal axes), and
    // the key's rows below it (one entry a row where the titles are long: write_plot).
    KeyShape key = key_shape(f);
    if (key.longest > 10) key.columns = 1;
    const double single = (f.equal_axes ? 8.5 : 6.0) + 0.42 * static_cast<double>(key.rows());
    g << "set terminal pdfcairo enhanced color font 'Helvetica,8' linewidth 0.6 size "
      << (f.panels.empty() ? fmt::format("8.5cm,{:.2f}cm", single)
                           : fmt::format("{:.2f}cm,{:.2f}cm", layout.width / 72.0 * 2.54, height / 72.0 * 2.54))
      << "\n";
  }
  g << "set output " << gnuplot_string(output) << "\n";
  g << "set grid lc rgb '#dddddd'\n";
  if (!f.panels.empty()) {
    // Margins in screen fractions: room for the tick and axis labels, and at the top for
    // the title and the legend; spacing for each panel's title and x label.
    g << fmt::format("set multiplot layout {},{} title {} margins {:.4f},0.97,{:.4f},{:.4f} spacing {:.4f},{:.4f}\n", rows,
                     columns, title_text(f.title, medium), 70.0 / layout.width * (medium == Medium::kScreen ? 1.2 : 0.55),
                     layout.bottom / height, 1.0 - (layout.title + layout.legend_row * legend_rows) / height,
                     0.1, layout.spacing / height);
  }
  std::size_t first_block = 0;
  for (const GnuplotFigure* plot : plots) {
    if (!f.panels.empty()) {  // what one panel set must not carry into the next
      g << "unset label\nunset arrow\nunset object\nunset logscale\nset autoscale\nset format x\nset format y\n"
           "set xtics autofreq\nset ytics autofreq\n";
    }
    write_plot(g, *plot, data, first_block, medium, !f.panels.empty() && !f.legend.empty());
    first_block += plot->series.size();
  }
  if (!f.panels.empty() && !f.legend.empty()) {
    // The legend as a plot of its own over the band below the title: no axes, only keys.
    g << fmt::format("set origin 0,{:.4f}\nset size 1,{:.4f}\n", 1.0 - (layout.legend_top + layout.legend_row * legend_rows) / height,
                     layout.legend_row * legend_rows / height)
      << "unset border\nunset tics\nunset grid\nunset title\nunset xlabel\nunset ylabel\nunset label\nunset arrow\n"
         "unset object\nunset logscale\nunset xzeroaxis\nunset yzeroaxis\nset margins 0,0,0,0\nset xrange [0:1]\nset yrange [0:1]\n"
         "set key inside center center horizontal maxcols 3 Left reverse samplen 3\nplot NaN notitle";
    write_legend_entries(g, f.legend);
    g << "\n";
  }
  if (!f.panels.empty()) g << "unset multiplot\n";
  g << "set output\n";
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

namespace {

bool is_executable_file(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && access(path.c_str(), X_OK) == 0;
}

// `name` in the folders of PATH, or "".
std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return "";
  const std::string all = path;
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = all.find(':', start);
    const std::string dir = all.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (is_executable_file(candidate)) return candidate.string();
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

}  // namespace

std::string resolve_gnuplot(const std::string& requested) {
  if (requested == "none") return "";
  if (requested.empty()) return find_gnuplot();
  if (requested.find('/') != std::string::npos) {
    if (!is_executable_file(requested)) {
      throw InputError(fmt::format("--gnuplot {}: no such executable file ('none' draws no figures)", requested));
    }
    return requested;
  }
  std::string found = on_path(requested);
  if (found.empty()) throw InputError(fmt::format("--gnuplot {}: no such program on PATH ('none' draws no figures)", requested));
  return found;
}

std::string find_gnuplot() {
  return on_path("gnuplot");
}

RenderedFigure render(const GnuplotFigure& figure, const std::string& directory, const std::string& gnuplot) {
  namespace fs = std::filesystem;
  GnuplotFigure ramped = figure;
  const GnuplotFigure f = apply_ramp_style(ramped) ? ramped : with_small_multiples(figure);
  RenderedFigure out{f.name, "", "", "", f.caption, f.title};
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
    g << "# " << printable_text(f.title) << "\n# Data: " << dat.filename().string()
      << " (one block per series, in plot order)\n# Draws " << f.name << ".svg (screen) and " << f.name
      << ".pdf (print).\n";
    const std::string data = gnuplot_string(dat.filename().string());
    write_figure(g, f, data, f.name + ".svg", Medium::kScreen);
    write_figure(g, f, data, f.name + ".pdf", Medium::kPrint);
    file.commit();
  }
  if (gnuplot.empty()) {
    out.reason = "gnuplot is not installed (scripts/install_deps.sh installs gnuplot-nox); the .dat and .gp "
                 "files are written";
    return out;
  }
  // gnuplot opens its outputs (and the log) by name, following a link: whatever stands at
  // those names is removed first, so that nothing is written outside the folder.
  for (const char* extension : {".svg", ".pdf", ".log"}) {
    std::error_code ec;
    fs::remove(fs::path(directory) / (f.name + extension), ec);
  }
  const int status = run_gnuplot(gnuplot, directory, gp.filename().string(), f.name + ".log");
  const fs::path svg = fs::path(directory) / (f.name + ".svg");
  const fs::path pdf = fs::path(directory) / (f.name + ".pdf");
  if (status != 0 || !fs::exists(svg) || fs::file_size(svg) == 0 || !fs::exists(pdf) || fs::file_size(pdf) == 0) {
    out.reason = fmt::format("gnuplot failed on {} (see {}.log)", gp.filename().string(), f.name);
    return out;
  }
  fs::remove(fs::path(directory) / (f.name + ".log"));
  out.svg = svg.filename().string();
  out.pdf = pdf.filename().string();
  return out;
}

}  // namespace ctrlsweep::reports
