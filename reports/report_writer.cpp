#include "reports/report_writer.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/common/closest_name.hpp"
#include "engine/common/input_error.hpp"
#include "reports/csv_field.hpp"
#include "reports/design_figures.hpp"
#include "reports/findings.hpp"
#include "reports/gnuplot_figure.hpp"
#include "reports/output_file.hpp"
#include "reports/paper_references.hpp"
#include "reports/report_data.hpp"
#include "reports/report_folder.hpp"
#include "reports/series_filter.hpp"
#include "reports/sweep_figures.hpp"
#include "reports/text_encoding.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The SVG element itself, without the XML prolog and doctype, for inlining.
// The SVG element of a figure file for inlining in the page, every id it defines
// (gnuplot writes the same ones, gnuplot_canvas, gpPt0, ..., in every file) and every
// reference to one (href='#id', url(#id)) given `prefix`, so that the ids of the page's
// figures are unique.
std::string inline_svg(const fs::path& path, const std::string& prefix) {
  const std::string svg = read_file(path);
  const auto start = svg.find("<svg");
  if (start == std::string::npos) return std::string();
  std::string out;
  out.reserve(svg.size() + 1024);
  static constexpr std::string_view kMarks[] = {" id=\"", " id='", "href=\"#", "href='#", "url(#"};
  for (std::size_t i = start; i < svg.size();) {
    bool marked = false;
    for (const std::string_view mark : kMarks) {
      if (svg.compare(i, mark.size(), mark) == 0) {
        out.append(mark);
        out += prefix;
        i += mark.size();
        marked = true;
        break;
      }
    }
    if (!marked) out += svg[i++];
  }
  return out;
}

// Every row of the sweep's family view, as CSV.
void write_csv(const storage::Database& db, const SweepInfo& sweep, const fs::path& path,
               const std::function<bool()>& stop_requested) {
  OutputFile file(path);
  std::ostream& out = file.stream();
  storage::Statement s = db.prepare(fmt::format("SELECT * FROM {} WHERE sweep = ? ORDER BY point_index", sweep.view));
  s.bind(1, sweep.name);
  for (int c = 0; c < s.columns(); ++c) out << (c ? "," : "") << csv_text_field(s.column_name(c));
  out << "\n";
  for (std::int64_t row = 0; s.step(); ++row) {
    if (row % 4096 == 0 && stop_requested && stop_requested()) throw ReportInterrupted();
    for (int c = 0; c < s.columns(); ++c) {
      if (c) out << ',';
      if (s.is_null(c)) continue;
      // SQLite's types: 1 integer, 2 real, 3 text, 4 blob. Only text can hold a formula.
      out << (s.column_type(c) == 2   ? fmt::format("{:.17g}", s.column_double(c))
              : s.column_type(c) == 1 ? s.column_text(c)
                                      : csv_text_field(s.column_text(c)));
    }
    out << "\n";
  }
  file.commit();
}

struct SweepSection {
  SweepInfo info;
  std::vector<RenderedFigure> figures;
  std::string csv;
};

std::string progress_line(const SweepInfo& s) {
  return fmt::format("{} of {} points stored ({} ok, {} failed, {} pending); status {}{}", s.ok + s.failed, s.total,
                     s.ok, s.failed, s.total - s.ok - s.failed, s.status,
                     s.partial() ? " — PARTIAL: the figures and tables show only the stored points" : "");
}

}  // namespace

ReportSummary write_report(const ReportOptions& options) {
  // Before anything is read or written: a named program that is not there is an InputError.
  const std::string gnuplot = resolve_gnuplot(options.gnuplot);
  const storage::Database db = storage::open_results_database_readonly(options.database);
  std::vector<SweepInfo> sweeps = load_sweeps(db);
  if (!options.sweep.empty()) {
    std::vector<std::string> names;  // for the suggestion
    for (const SweepInfo& s : sweeps) names.push_back(s.name);
    std::erase_if(sweeps, [&](const SweepInfo& s) { return s.name != options.sweep; });
    if (sweeps.empty()) {
      throw InputError(fmt::format("--sweep: no sweep named '{}' in {}{}", options.sweep, options.database,
                                   did_you_mean(options.sweep, {names.begin(), names.end()})));
    }
  }
  // The reader's --show, checked before anything is written: every key varied by a
  // reported sweep, every value one that a sweep has.
  const SeriesFilter filter(options.show);
  for (const ShownValues& shown : filter.shown()) {
    std::set<std::string> keys;
    std::vector<nlohmann::json> values;  // of this key, over the reported sweeps
    for (const SweepInfo& sweep : sweeps) {
      const std::string method_key = sweep.grid["method_parameter"].get<std::string>();
      keys.insert(method_key);
      if (method_key == shown.key) values.insert(values.end(), sweep.grid["methods"].begin(), sweep.grid["methods"].end());
      for (const auto& a : sweep.grid["axes"]) {
        keys.insert(a["key"].get<std::string>());
        if (a["key"] == shown.key) values.insert(values.end(), a["values"].begin(), a["values"].end());
      }
    }
    if (!keys.contains(shown.key)) {
      throw InputError(fmt::format("--show {}: no reported sweep varies {} (they vary: {})", shown.key, shown.key,
                                   fmt::join(keys, ", ")));
    }
    for (const std::string& wanted : shown.values) {
      if (std::any_of(values.begin(), values.end(), [&](const auto& v) { return SeriesFilter::matches(v, wanted); })) continue;
      std::vector<std::string> present;
      for (const auto& v : values) {
        const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
        if (present.size() < 12 && std::find(present.begin(), present.end(), text) == present.end()) present.push_back(text);
      }
      throw InputError(fmt::format("--show {}={}: no reported sweep has {} = {} (it has: {}{})", shown.key, wanted,
                                   shown.key, wanted, fmt::join(present, ", "), values.size() > present.size() ? ", ..." : ""));
    }
  }
  const fs::path dir(options.directory);
  const std::vector<std::string> previous = previous_report_files(dir);  // refuses a folder that is not a report
  std::error_code ec;
  fs::create_directories(dir / "figures", ec);
  fs::create_directories(dir / "csv", ec);
  if (ec) throw InputError(fmt::format("--out: cannot create '{}': {}", options.directory, ec.message()));
  // A report writes inside its folder only: a csv/ or figures/ that is a link (to anywhere)
  // is refused, not written through.
  for (const char* sub : {"figures", "csv"}) {
    if (!fs::is_directory(fs::symlink_status(dir / sub, ec))) {
      throw InputError(fmt::format("--out {}: {} is a symbolic link or not a folder; a report writes only inside its "
                                   "folder (remove it and run again)",
                                   options.directory, (dir / sub).string()));
    }
  }

  ReportSummary summary;
  std::vector<SweepSection> sections;
  std::set<std::string> figure_names;
  for (const SweepInfo& sweep : sweeps) {
    const auto check_stop = [&] {
      if (options.stop_requested && options.stop_requested()) throw ReportInterrupted();
    };
    check_stop();
    SweepSection section{sweep, {}, "csv/" + file_stem(sweep.name) + ".csv"};
    write_csv(db, sweep, dir / section.csv, options.stop_requested);
    std::vector<GnuplotFigure> figures = sweep_figures(db, sweep, filter);
    for (auto& f : design_figures(db, sweep, filter)) figures.push_back(std::move(f));
    for (GnuplotFigure& f : figures) {
      check_stop();
      // Two texts from the file may make one file stem ("a.b", "a_b"): the second is numbered.
      for (int n = 2; !figure_names.insert(f.name).second; ++n) f.name = fmt::format("{}-{}", f.name, n);
      section.figures.push_back(render(f, (dir / "figures").string(), gnuplot));
      ++(section.figures.back().svg.empty() ? summary.figures_missing : summary.figures);
    }
    sections.push_back(std::move(section));
  }
  const std::vector<Finding> findings = compute_findings(db);
  summary.sweeps = static_cast<int>(sections.size());
  summary.findings = static_cast<int>(findings.size());

  const std::string generated = storage::utc_now();
  std::ostringstream md, html;
  md << "# ctrlsweep report\n\nDatabase: " << markdown_text(options.database) << ", generated " << generated << ". "
     << sections.size() << " sweep(s), " << summary.figures << " figure(s)"
     << (summary.figures_missing ? fmt::format(", {} figure(s) not rendered", summary.figures_missing) : "") << ".\n\n";
  // Narrow screens: the page scales to the device, wide tables scroll inside their box
  // and figures shrink to the width.
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ctrlsweep report</title>\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
          "<style>body{font-family:Helvetica,Arial,sans-serif;max-width:1000px;margin:2em auto;padding:0 0.5em;color:#222}"
          "table{border-collapse:collapse;margin:1em 0;display:block;overflow-x:auto;max-width:100%}"
          "figure svg{max-width:100%;height:auto}td,th{border:1px solid #bbb;padding:4px 8px;text-align:left}"
          "figure{margin:1.5em 0}figcaption{font-size:90%;color:#444}.partial{color:#a00;font-weight:bold}"
          "table.evidence{margin:0.5em 0 0;font-size:90%}.verdict{font-weight:bold}.missing{color:#a00}</style></head><body>\n"
       << "<h1>ctrlsweep report</h1>\n<p>Database: <code>" << html_text(options.database) << "</code>, generated "
       << generated << ". " << sections.size() << " sweep(s), " << summary.figures << " figure(s)"
       << (summary.figures_missing ? fmt::format(", {} figure(s) not rendered", summary.figures_missing) : "")
       << ".</p>\n";

  md << "## Findings\n\n| claim | verdict | what the data says |\n| --- | --- | --- |\n";
  html << "<h2 id=\"findings\">Findings</h2>\n<table><tr><th>claim</th><th>verdict</th><th>what the data says</th></tr>\n";
  for (const Finding& f : findings) {
    md << "| " << markdown_text(f.claim) << " | **" << markdown_text(f.verdict) << "** | " << markdown_text(f.evidence)
       << " |\n";
    html << "<tr><td>" << html_text(f.claim) << "</td><td class=\"verdict\">" << html_text(f.verdict) << "</td><td>"
         << html_text(f.evidence);
    if (!f.table.empty()) {
      html << "<table class=\"evidence\">";
      for (std::size_t r = 0; r < f.table.size(); ++r) {
        html << "<tr>";
        for (const std::string& cell : f.table[r]) html << (r ? "<td>" : "<th>") << html_text(cell) << (r ? "</td>" : "</th>");
        html << "</tr>";
      }
      html << "</table>";
    }
    html << "</td></tr>\n";
  }
  html << "</table>\n";
  // Markdown has no table inside a table cell: a finding's own table follows the list.
  for (const Finding& f : findings) {
    if (f.table.empty()) continue;
    md << "\n" << markdown_text(f.claim) << "\n\n";
    for (std::size_t r = 0; r < f.table.size(); ++r) {
      md << "|";
      for (const std::string& cell : f.table[r]) md << " " << markdown_text(cell) << " |";
      md << "\n";
      if (r == 0) {
        md << "|";
        for (std::size_t c = 0; c < f.table[r].size(); ++c) md << " --- |";
        md << "\n";
      }
    }
  }
  md << "\n## Sweeps\n\n| sweep | scenario | status | stored | ok | failed | total |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  html << "<h2>Sweeps</h2>\n<table><tr><th>sweep</th><th>scenario</th><th>status</th><th>ok</th><th>failed</th>"
          "<th>total</th></tr>\n";
  // Each sweep's section id: "sweep." and its name's file stem (a figure's id, its file
  // stem, has no '.'), numbered where two names give one stem: every id of the page is
  // unique (the inline figures' own ids are prefixed, inline_svg).
  std::vector<std::string> section_ids;
  {
    std::set<std::string> used;
    for (const auto& s : sections) {
      std::string id = "sweep." + file_stem(s.info.name);
      for (int n = 2; !used.insert(id).second; ++n) id = "sweep." + file_stem(s.info.name) + "." + std::to_string(n);
      section_ids.push_back(id);
    }
  }
  const auto section_id = [&](const SweepSection& s) { return section_ids[static_cast<std::size_t>(&s - sections.data())]; };
  for (const auto& s : sections) {
    const SweepInfo& i = s.info;
    md << "| " << markdown_text(i.name) << " | " << markdown_text(i.scenario) << " | " << markdown_text(i.status)
       << (i.partial() ? " (partial)" : "") << " | "
       << i.ok + i.failed << " | " << i.ok << " | " << i.failed << " | " << i.total << " |\n";
    html << "<tr><td><a href=\"#" << html_text(section_id(s)) << "\">" << html_text(i.name) << "</a></td><td>"
         << html_text(i.scenario) << "</td><td" << (i.partial() ? " class=\"partial\"" : "") << ">"
         << html_text(i.status) << (i.partial() ? " (partial)" : "") << "</td><td>" << i.ok << "</td><td>"
         << i.failed << "</td><td>" << i.total << "</td></tr>\n";
  }
  html << "</table>\n";
  std::size_t figure_number = 0;
  for (const auto& s : sections) {
    const SweepInfo& i = s.info;
    const std::string reference = paper_reference(i.name);
    md << "\n## " << markdown_text(i.name) << "\n\n" << markdown_text(i.description) << "\n\n";
    if (!reference.empty()) md << "*Paper:* " << markdown_text(reference) << "\n\n";
    md << markdown_text(progress_line(i)) << ". Data: [" << markdown_text(s.csv) << "](" << s.csv << ").\n";
    html << "<h2 id=\"" << html_text(section_id(s)) << "\">" << html_text(i.name) << "</h2>\n<p>"
         << html_text(i.description) << "</p>\n";
    if (!reference.empty()) html << "<p><em>Paper:</em> " << html_text(reference) << "</p>\n";
    html << "<p" << (i.partial() ? " class=\"partial\"" : "") << ">"
         << html_text(progress_line(i)) << ". Data: <a href=\"" << html_text(s.csv) << "\">" << html_text(s.csv)
         << "</a>.</p>\n";
    bool narrowed = false;
    for (const ShownValues& shown : filter.shown()) {
      narrowed = narrowed || i.grid["method_parameter"] == shown.key;
      for (const auto& a : i.grid["axes"]) narrowed = narrowed || a["key"] == shown.key;
    }
    if (narrowed) {
      const std::string shown = "Figures show only the points with " + filter.description() +
                                " (report --show); the CSV and the findings use every point.";
      md << "\n" << markdown_text(shown) << "\n";
      html << "<p>" << html_text(shown) << "</p>\n";
    }
    for (const RenderedFigure& f : s.figures) {
      if (f.svg.empty()) {
        md << "\n*Figure " << markdown_text(f.name) << " not rendered: " << markdown_text(f.reason) << ".*\n";
        html << "<p class=\"missing\">Figure <code>" << html_text(f.name) << "</code> not rendered: "
             << html_text(f.reason) << ".</p>\n";
        continue;
      }
      md << "\n![" << markdown_text(f.title) << "](figures/" << f.svg << ")\n\n" << markdown_text(f.caption)
         << " Sweep " << markdown_text(i.name) << "."
         << " (for print: figures/" << markdown_text(f.pdf) << "; data: figures/" << markdown_text(f.name)
         << ".dat, script: figures/" << markdown_text(f.name) << ".gp)\n";
      ++figure_number;
      html << "<figure id=\"" << html_text(f.name) << "\">"
           << inline_svg(dir / "figures" / f.svg, fmt::format("fig{}-", figure_number)) << "<figcaption>"
           << html_text(f.caption) << " Sweep <code>" << html_text(i.name) << "</code>."
           << " For print: <a href=\"figures/" << html_text(f.pdf) << "\">figures/" << html_text(f.pdf)
           << "</a>. Data: <code>figures/" << html_text(f.name) << ".dat</code>, script: <code>figures/"
           << html_text(f.name) << ".gp</code>.</figcaption></figure>\n";
    }
  }
  // A self-check a browser runs on load: every inline figure must have a drawn extent.
  html << "<p id=\"render-check\">render check: not run (JavaScript is off)</p>\n<script>\n"
          "(function () {\n"
          "  var figures = document.querySelectorAll('figure > svg'), drawn = 0;\n"
          "  for (var i = 0; i < figures.length; ++i) {\n"
          "    var box = figures[i].getBBox();\n"
          "    if (box.width > 0 && box.height > 0) ++drawn;\n"
          "    else console.error('figure not rendered: ' + figures[i].parentNode.id);\n"
          "  }\n"
          "  document.getElementById('render-check').textContent =\n"
          "      'render check: ' + drawn + ' of ' + figures.length + ' figures rendered';\n"
          "})();\n</script>\n</body></html>\n";
  summary.html = (dir / "index.html").string();
  summary.markdown = (dir / "report.md").string();
  // Written last, each renamed into place whole: a report whose index.html exists is
  // complete.
  write_file(summary.html, html.str());
  write_file(summary.markdown, md.str());
  // What this report wrote, then the earlier report's files it did not write removed.
  std::vector<std::string> written = {"index.html", "report.md"};
  for (const SweepSection& s : sections) {
    written.push_back(s.csv);
    for (const RenderedFigure& f : s.figures) {
      // The SVG and gnuplot's log too when rendering failed: what gnuplot left is the report's.
      for (const char* extension : {".dat", ".gp", ".svg", ".pdf", ".log"}) {
        if (std::string(extension) == ".dat" || std::string(extension) == ".gp" ||
            fs::exists(dir / "figures" / (f.name + extension))) {
          written.push_back("figures/" + f.name + extension);
        }
      }
    }
  }
  finish_report_folder(dir, written, previous);
  return summary;
}

}  // namespace ctrlsweep::reports
