#include "reports/figure_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "engine/catalog/scenario_catalog.hpp"
#include "reports/figure_style.hpp"
#include "reports/text_encoding.hpp"

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("figure check: cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text a single-quoted gnuplot string of enhanced text shows, in the notation it was
// written from: escapes dropped, x_{i} as x_i, Greek letters by name, so
// that a label compares with the key it names (both passed through here).
std::string shown_text(std::string_view quoted) {
  std::string s(quoted);
  if (s.size() >= 2 && s.front() == '\'' && s.back() == '\'') s = s.substr(1, s.size() - 2);
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    if (s[i] == '\'' && i + 1 < s.size() && s[i + 1] == '\'') {
      out += '\'';
      i += 2;
    } else if (s[i] == '\\' && i + 1 < s.size()) {
      out += s[i + 1];
      i += 2;
    } else if ((s[i] == '_' || s[i] == '^') && i + 1 < s.size() && s[i + 1] == '{') {
      out += s[i];
      i += 2;
    } else if (s[i] == '{' || s[i] == '}') {
      ++i;
    } else {
      bool greek = false;
      for (const GreekName& g : greek_names()) {
        if (s.compare(i, g.letter.size(), g.letter) == 0) {
          out += g.name;
          i += g.letter.size();
          greek = true;
          break;
        }
      }
      constexpr std::string_view kCircumflex = "\u0302";  // omega-hat
      if (!greek && s.compare(i, kCircumflex.size(), kCircumflex) == 0) {
        out += "_hat";
        i += kCircumflex.size();
        greek = true;
      }
      if (!greek) out += s[i++];
    }
  }
  return out;
}

// Quantities with a unit, by the text an axis label names them with.
const std::map<std::string, std::string>& units() {
  static const std::map<std::string, std::string> table = [] {
    std::map<std::string, std::string> t;
    const auto add = [&](std::string_view name, std::string unit) { t[shown_text(gnuplot_enhanced_string(name))] = unit; };
    for (const auto& scenario : scenario_registry()) {
      for (const ParameterSpec& p : scenario->schema().specs()) {
        if (!p.unit.empty()) add(p.name, p.unit);
      }
    }
    for (const auto& [name, unit] : std::vector<std::pair<std::string, std::string>>{
             {"t", "s"}, {"k t", "s"}, {"w", "rad/s"}, {"Re s", "1/s"}, {"Im s", "rad/s"}, {"attenuation", "dB"},
             {"overshoot", "%"}, {"settling time", "s"}, {"rise time", "s"}, {"|G(jw)|", "dB"}, {"arg G(jw)", "deg"},
             {"theta1", "rad"}, {"theta2", "rad"}}) {
      add(name, unit);
    }
    return t;
  }();
  return table;
}

struct Range {
  std::optional<double> low, high;
};

// "[a:b]" with either end "*" (or empty): autoscaled there; ends in either order.
Range parse_range(const std::string& text) {
  Range r;
  const std::size_t open = text.find('['), colon = text.find(':', open), close = text.find(']', colon);
  if (open == std::string::npos || colon == std::string::npos || close == std::string::npos) return r;
  const auto end = [](const std::string& part) -> std::optional<double> {
    char* stop = nullptr;
    const double v = std::strtod(part.c_str(), &stop);
    if (stop == part.c_str()) return std::nullopt;
    return v;
  };
  const auto a = end(text.substr(open + 1, colon - open - 1)), b = end(text.substr(colon + 1, close - colon - 1));
  if (a && b && *a > *b) {
    r.low = b;
    r.high = a;
  } else {
    r.low = a;
    r.high = b;
  }
  return r;
}

bool outside(double v, const Range& r, bool log) {
  if (log && v <= 0.0) return true;
  const double span = r.low && r.high ? std::abs(*r.high - *r.low) : std::abs(v);
  const double slack = 1e-9 * std::max(span, 1e-300);
  return (r.low && v < *r.low - slack) || (r.high && v > *r.high + slack);
}

// The data blocks of a .dat, in order: rows of numbers (NaN rows kept, not checked).
std::vector<std::vector<std::vector<double>>> data_blocks(const std::string& dat) {
  std::vector<std::vector<std::vector<double>>> blocks(1);
  std::istringstream in(dat);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2) blocks.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    std::istringstream row(line);
    std::vector<double> values;
    std::string cell;
    while (row >> cell) values.push_back(std::strtod(cell.c_str(), nullptr));
    blocks.back().push_back(std::move(values));
  }
  while (!blocks.empty() && blocks.back().empty()) blocks.pop_back();
  return blocks;
}

struct Clause {
  bool keyentry = false;
  int block = -1;
  std::string style, colour, dash, marker;
  bool titled = false;
  std::string title;
};

// The single-quoted gnuplot string that starts at text[at] ('' inside it is a quote),
// with its quotes; "" when text[at] is no quote.
std::string quoted_at(const std::string& text, std::size_t at) {
  if (at >= text.size() || text[at] != '\'') return "";
  std::size_t end = at + 1;
  while (end < text.size()) {
    if (text[end] == '\'' && end + 1 < text.size() && text[end + 1] == '\'') {
      end += 2;
    } else if (text[end] == '\'') {
      break;
    } else {
      ++end;
    }
  }
  return text.substr(at, end + 1 - at);
}

// Where the word `word` (followed by a space) starts as a word of `text`, or npos.
std::size_t word_at(const std::string& text, const std::string& word) {
  for (std::size_t at = text.find(word + " "); at != std::string::npos; at = text.find(word + " ", at + 1)) {
    if (at == 0 || text[at - 1] == ' ') return at;
  }
  return std::string::npos;
}

// The token after the word `word` ("index 3" -> "3"), or "".
std::string token_after(const std::string& text, const std::string& word) {
  const std::size_t at = word_at(text, word);
  if (at == std::string::npos) return "";
  const std::size_t start = at + word.size() + 1;
  // A dash pattern "(16,6)" is one token, commas and all.
  const std::size_t end = start < text.size() && text[start] == '(' ? text.find(')', start) + 1
                                                                    : text.find_first_of(" ,\\", start);
  return text.substr(start, end == std::string::npos || end == 0 ? std::string::npos : end - start);
}

Clause parse_clause(const std::string& text) {
  Clause c;
  c.keyentry = text.find("keyentry") != std::string::npos;
  if (const std::string index = token_after(text, "index"); !index.empty()) c.block = std::atoi(index.c_str());
  c.style = token_after(text, "with");
  c.dash = token_after(text, "dt");
  c.marker = token_after(text, "pt");
  if (const std::size_t at = word_at(text, "lc rgb"); at != std::string::npos) {
    const std::string colour = quoted_at(text, at + 7);
    if (colour.size() >= 2) c.colour = colour.substr(1, colour.size() - 2);
  }
  if (const std::size_t at = word_at(text, "title"); at != std::string::npos) {
    const std::string title = quoted_at(text, at + 6);
    c.titled = !title.empty();
    c.title = shown_text(title);
  }
  std::transform(c.colour.begin(), c.colour.end(), c.colour.begin(), [](unsigned char ch) { return std::toupper(ch); });
  return c;
}

// What a series looks like: lines by colour and dash, points by colour and marker.
std::string look_of(const Clause& c) {
  const bool line = c.style != "points", mark = c.style != "lines";
  return c.colour + "|" + (line ? c.dash : "-") + "|" + (mark ? c.marker : "-");
}

bool near_white(std::string colour) {
  std::transform(colour.begin(), colour.end(), colour.begin(), [](unsigned char ch) { return std::tolower(ch); });
  colour.erase(std::remove(colour.begin(), colour.end(), ' '), colour.end());
  int r = -1, g = -1, b = -1;
  if (colour == "white") return true;
  if (colour.size() == 7 && colour[0] == '#') {
    r = std::stoi(colour.substr(1, 2), nullptr, 16);
    g = std::stoi(colour.substr(3, 2), nullptr, 16);
    b = std::stoi(colour.substr(5, 2), nullptr, 16);
  } else if (std::sscanf(colour.c_str(), "rgb(%d,%d,%d)", &r, &g, &b) != 3) {
    return false;
  }
  // Relative luminance (sRGB, linearised) above 0.9: no contrast against white.
  const auto linear = [](int c) {
    const double v = c / 255.0;
    return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  return 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b) > 0.9;
}

// The value of attribute `name` in a tag's attribute text (quoted either way), or "".
std::string attribute(const std::string& attributes, const std::string& name) {
  for (std::size_t at = attributes.find(name + "="); at != std::string::npos; at = attributes.find(name + "=", at + 1)) {
    if (at > 0 && attributes[at - 1] != ' ') continue;  // stroke= inside stroke-width= is no match
    const std::size_t open = at + name.size() + 1;
    if (open >= attributes.size() || (attributes[open] != '"' && attributes[open] != '\'')) continue;
    const std::size_t close = attributes.find(attributes[open], open + 1);
    if (close == std::string::npos) return "";
    return attributes.substr(open + 1, close - open - 1);
  }
  return "";
}

// Groups of the SVG that stroke in white and draw something: gnuplot writes a style as
// <g color=... stroke=...> around the paths it applies to.
std::vector<std::string> white_strokes(const std::string& svg) {
  std::vector<std::string> found;
  const std::size_t defs_end = svg.find("</defs>");
  for (std::size_t at = svg.find("<g "); at != std::string::npos; at = svg.find("<g ", at + 1)) {
    const std::size_t close = svg.find('>', at);
    if (close == std::string::npos) break;
    if (defs_end != std::string::npos && at < defs_end) continue;
    const std::string attributes = svg.substr(at + 3, close - at - 3);
    const std::string colour = attribute(attributes, "color"), stroke = attribute(attributes, "stroke");
    const std::string effective = stroke == "currentColor" ? colour : stroke;
    if (effective.empty() || stroke == "none" || !near_white(effective)) continue;
    // Anything drawn before this group closes (gnuplot's style groups do not nest).
    const std::size_t end = svg.find("</g>", close);
    const std::string body = svg.substr(close + 1, end == std::string::npos ? std::string::npos : end - close - 1);
    if (body.find("<path") != std::string::npos || body.find("<use") != std::string::npos ||
        body.find("<line") != std::string::npos || body.find("<polyline") != std::string::npos ||
        body.find("<circle") != std::string::npos) {
      found.push_back(attributes);
    }
  }
  return found;
}

}  // namespace

std::vector<FigureProblem> check_figure(const fs::path& gp_path) {
  const std::string name = gp_path.stem().string();
  std::vector<FigureProblem> problems;
  const auto problem = [&](std::string rule, std::string detail) {
    problems.push_back({name, std::move(rule), std::move(detail)});
  };
  const std::string gp = read_text(gp_path);
  const auto blocks = data_blocks(read_text(fs::path(gp_path).replace_extension(".dat")));
  const fs::path svg_path = fs::path(gp_path).replace_extension(".svg");
  if (fs::exists(svg_path)) {
    for (const std::string& g : white_strokes(read_text(svg_path))) problem("white-stroke", "<g " + g + ">");
  }
  // The script's commands, continuation lines joined into the plot command's clauses.
  std::vector<std::string> lines;
  {
    std::istringstream in(gp);
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
  }
  Range x, y;
  bool log_x = false, log_y = false, key = true, clipped = false, started = false;
  std::string xlabel, ylabel;
  int plot_number = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("set terminal", 0) == 0) {
      if (started) break;  // the print pass: the same commands again
      started = true;
    }
    if (line.rfind("# clipped:", 0) == 0) clipped = true;
    if (line == "reset") x = y = {}, log_x = log_y = false, key = true;
    if (line.rfind("set xrange", 0) == 0) x = parse_range(line);
    if (line.rfind("set yrange", 0) == 0) y = parse_range(line);
    if (line == "set autoscale") x = y = {};
    if (line == "unset key") key = false;
    if (line == "unset xlabel") xlabel.clear();
    if (line == "unset ylabel") ylabel.clear();
    if (line.rfind("set key", 0) == 0) key = true;
    if (line == "set logscale x") log_x = true;
    if (line == "set logscale y") log_y = true;
    if (line == "unset logscale") log_x = log_y = false;
    for (const char axis : {'x', 'y'}) {
      const std::string command = std::string("set ") + axis + "label ";
      if (line.rfind(command, 0) == 0) (axis == 'x' ? xlabel : ylabel) = shown_text(quoted_at(line, command.size()));
    }
    if (line.rfind("plot ", 0) != 0) continue;
    ++plot_number;
    std::vector<Clause> clauses;
    for (std::string clause = line.substr(5);;) {
      const bool more = !clause.empty() && clause.back() == '\\';
      clauses.push_back(parse_clause(clause));
      if (!more || i + 1 >= lines.size()) break;
      clause = lines[++i];
    }
    const std::string where = fmt::format("plot {}", plot_number);
    // Styles apart, the series' and the legend's entries each.
    std::map<std::string, std::string> series_looks, entry_looks;
    std::size_t labelled = 0;
    for (const Clause& c : clauses) {
      if (c.style == "image" || (c.style.empty() && !c.keyentry) || c.colour.empty()) continue;
      auto& looks = c.keyentry ? entry_looks : series_looks;
      const std::string look = look_of(c);
      if (const auto it = looks.find(look); it != looks.end()) {
        problem("same-style", fmt::format("{}: '{}' and '{}' both {}", where, it->second, c.title, look));
      } else {
        looks[look] = c.title;
      }
    }
    for (const Clause& c : clauses) labelled += c.titled && key;
    if (labelled > kMaxCurvesPerPanel) problem("crowded", fmt::format("{}: {} labelled entries in one key", where, labelled));
    // Every point inside the plot's ranges, unless the cut is declared.
    if (!clipped) {
      for (const Clause& c : clauses) {
        if (c.keyentry || c.block < 0 || c.style == "image" || static_cast<std::size_t>(c.block) >= blocks.size()) continue;
        std::size_t out = 0;
        for (const auto& row : blocks[static_cast<std::size_t>(c.block)]) {
          if (row.size() < 2 || !std::isfinite(row[0]) || !std::isfinite(row[1])) continue;
          out += outside(row[0], x, log_x) || outside(row[1], y, log_y);
        }
        if (out > 0) {
          problem("outside-range", fmt::format("{}: {} point(s) of '{}' (data block {}) outside the plotted range", where,
                                               out, c.title, c.block));
        }
      }
    }
    clipped = false;
    // Units on the axes that name a quantity with one.
    for (const std::string* label : {&xlabel, &ylabel}) {
      const std::size_t paren = label->rfind(" (");
      const std::string quantity = label->substr(0, paren);
      const auto unit = units().find(quantity);
      if (unit == units().end()) continue;
      if (label->find("(" + unit->second + ")") == std::string::npos) {
        problem("no-unit", fmt::format("{}: axis '{}' without its unit ({})", where, *label, unit->second));
      }
    }
  }
  return problems;
}

std::vector<FigureProblem> check_figures(const fs::path& directory) {
  std::vector<fs::path> scripts;
  for (const auto& entry : fs::directory_iterator(directory)) {
    if (entry.path().extension() == ".gp") scripts.push_back(entry.path());
  }
  std::sort(scripts.begin(), scripts.end());
  std::vector<FigureProblem> problems;
  for (const fs::path& gp : scripts) {
    for (FigureProblem& p : check_figure(gp)) problems.push_back(std::move(p));
  }
  return problems;
}

}  // namespace ctrlsweep::reports
