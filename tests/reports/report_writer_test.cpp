// Reports from a results database alone: findings computed from the data (change the
// data, the sentence changes), figures with their .dat/.gp, partial sweeps marked, a
// report without gnuplot, and the HTML loaded in headless Chromium with every figure
// drawn, no console errors, and a screenshot left for inspection.
#include "reports/report_writer.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/common/input_error.hpp"
#include "reports/findings.hpp"
#include "reports/gnuplot_figure.hpp"
#include "storage/schema.hpp"
#include "sweeps/sweep_runner.hpp"

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

ReportOptions report_options(std::string database, std::string sweep, std::string directory, std::string gnuplot) {
  ReportOptions options;
  options.database = std::move(database);
  options.sweep = std::move(sweep);
  options.directory = std::move(directory);
  options.gnuplot = std::move(gnuplot);
  return options;
}

std::string spec_path(const std::string& name) {
  return std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/specs/" + name + ".toml";
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each test of the suite in its own process.
    dir_ = fs::temp_directory_path() / ("ctrlsweep_report_test_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "results.db").string();
    RunOptions options;
    options.threads = 2;
    for (const char* spec : {"cra_theorem1_family", "cra_theorem2_families", "pendubot_table1", "demo_cra_cdm_orders",
                             "didf_ex1_time_responses", "didf_ex2_printed_gain", "demo_didf_frequency",
                             "didf_ex1_frequency", "didf_ex1_frequency_manual", "didf_ex1_low_high_frequency", "didf_ex2_l_study", "didf_ex2_adaptive_comparison",
                             "cra_vs_cdm_orders"}) {
      run_sweep(load_sweep_spec(spec_path(spec)), db_, options);
    }
    // Sweeps of this test's own, every trace kept: `solver` and `grid` are TOML bodies.
    const auto run_traced = [&](const std::string& name, const std::string& scenario, const std::string& methods,
                                const std::string& solver, const std::string& grid) {
      run_sweep(parse_sweep_spec("[sweep]\nname = \"" + name + "\"\nscenario = \"" + scenario + "\"\nmethods = " +
                                     methods + "\n[solver]\n" + solver + "[grid]\n" + grid + "[traces]\nkeep = \"all\"\n",
                                 name + ".toml"),
                db_, options);
    };
    // A tau x order family of 24 step responses (a crowded figure and a log-spaced map).
    run_traced("tau-order", "transient", R"(["cra"])", "", "order = [3, 4, 5, 6, 7, 8]\ntau = { logspace = [0.0, 1.0, 4] }\n");
    // Small multiples with a second factor (rho, read by didf only), and more text-axis
    // combinations than figures (one figure, every run in it).
    run_traced("facet", "didf_ex1", R"(["didf", "afc_fixed"])", "horizon = 0.3\n",
               "w_d = [90.0, 100.0, 110.0]\nrho = [20.0, 40.0]\n");
    run_traced("text-groups", "didf_ex1", R"(["didf"])", "horizon = 0.3\n",
               "injection = [\"subtract\", \"add\"]\nshifter = [\"allpass\", \"derivative\"]\n"
               "profile = [\"constant\", \"step\", \"drift\"]\n");
    // A partial sweep: one shard of two.
    options.shard_count = 2;
    run_sweep(load_sweep_spec(spec_path("pendubot_k_scaling")), db_, options);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static const Finding& finding(const std::vector<Finding>& all, const std::string& start) {
    for (const auto& f : all) {
      if (f.claim.rfind(start, 0) == 0) return f;
    }
    static const Finding none{"", "missing", ""};
    ADD_FAILURE() << "no finding starting " << start;
    return none;
  }
  static fs::path dir_;
  static std::string db_;
};

fs::path ReportTest::dir_;
std::string ReportTest::db_;

TEST_F(ReportTest, FindingsComeFromTheData) {
  {
    const storage::Database db = storage::open_results_database_readonly(db_);
    const std::vector<Finding> all = compute_findings(db);
    EXPECT_EQ(finding(all, "Theorem 1").verdict, "holds");
    EXPECT_EQ(finding(all, "Theorem 2").verdict, "holds");
    EXPECT_NE(finding(all, "Theorem 2").evidence.find("4/4"), std::string::npos) << finding(all, "Theorem 2").evidence;
    EXPECT_EQ(finding(all, "Pendubot").verdict, "holds") << finding(all, "Pendubot").evidence;
    EXPECT_NE(finding(all, "Pendubot").evidence.find("8 of the table's 8 rows"), std::string::npos)
        << finding(all, "Pendubot").evidence;
    EXPECT_EQ(finding(all, "DIDF injection sign").verdict, "holds") << finding(all, "DIDF injection sign").evidence;
    EXPECT_EQ(finding(all, "DIDF Example 2's printed gain").verdict, "holds");
    EXPECT_NE(finding(all, "DIDF Example 2's printed gain").evidence.find("kc = 50: unstable_nominal"), std::string::npos);
    EXPECT_NE(finding(all, "DIDF with").evidence.find("Sweep didf-ex1-frequency"), std::string::npos);  // the largest
    // Per method and coefficients as a table, best first; the manual pair from its own sweep.
    const auto& methods = finding(all, "DIDF with").table;
    ASSERT_GT(methods.size(), 8u);
    EXPECT_EQ(methods[1][0], "afc_known");
    const auto manual = std::find_if(methods.begin(), methods.end(), [](const auto& row) {
      return row[0] == "didf" && row[1] == "manual (-100, -3)";
    });
    ASSERT_NE(manual, methods.end());
    EXPECT_EQ((*manual)[3].substr(0, 3), "-28") << (*manual)[3];
    EXPECT_EQ((*manual)[2], "didf-ex1-frequency-manual");
    EXPECT_NE(finding(all, "DIDF with").evidence.find("best first in the table: afc_known (mean -60"), std::string::npos)
        << finding(all, "DIDF with").evidence;
    EXPECT_EQ(finding(all, "CRA (alpha").verdict, "measured");
    EXPECT_NE(finding(all, "CRA (alpha").evidence.find("CRA settles faster at 7/8 orders"), std::string::npos)
        << finding(all, "CRA (alpha").evidence;
    // Per order as a table: a header and one row per order, the last column agreeing
    // with the sentence.
    const auto& table = finding(all, "CRA (alpha").table;
    ASSERT_EQ(table.size(), 9u);
    EXPECT_EQ(table[0].front(), "order");
    EXPECT_EQ(std::count_if(table.begin() + 1, table.end(), [](const auto& row) { return row.back() == "CRA"; }), 7);
    for (std::size_t r = 1; r < table.size(); ++r) EXPECT_EQ(table[r].size(), table[0].size());
  }
  // Change the data: the sentences follow.
  const std::string copy = (dir_ / "edited.db").string();
  {
    storage::Database source = storage::open_results_database(db_);
    source.execute("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  fs::copy_file(db_, copy, fs::copy_options::overwrite_existing);
  {
    storage::Database db = storage::open_results_database(copy);
    db.execute("UPDATE results_pendubot SET k1 = k1 + 0.5 WHERE linearization = 'top' AND design = 'cdm'");
    db.execute("UPDATE results_disturbance SET status = 'diverged', attenuation_db = NULL WHERE point_method = "
               "'afc_known' AND row_id / 4294967296 = (SELECT id FROM sweeps WHERE name = 'didf-ex1-frequency')");
    db.execute("UPDATE results_transient SET overshoot_pct = overshoot_pct + 3 WHERE design = 'scaled' AND "
               "scaling = 'ratio' AND base = 'chebyshev7' AND abs(k - 2) < 1e-9");
  }
  const storage::Database db = storage::open_results_database_readonly(copy);
  const std::vector<Finding> all = compute_findings(db);
  EXPECT_EQ(finding(all, "Pendubot").verdict, "fails");
  // 0.5 + 0.0035 off in units of 0.01 (two printed decimals), the row named.
  EXPECT_NE(finding(all, "Pendubot").evidence.find("49.65 of the last printed place"), std::string::npos)
      << finding(all, "Pendubot").evidence;
  EXPECT_NE(finding(all, "Pendubot").evidence.find("off: top cdm"), std::string::npos) << finding(all, "Pendubot").evidence;
  const auto& gains = finding(all, "Pendubot").table;
  const auto cdm = std::find_if(gains.begin(), gains.end(), [](const auto& row) { return row[1] == "cdm"; });
  ASSERT_NE(cdm, gains.end());
  EXPECT_EQ((*cdm)[2], "[-4.06, -1.15, -8.01, -0.96]");
  EXPECT_EQ((*cdm)[4], "49.65") << (*cdm)[4];
  // A method with no ok point has no mean: last in the table, never "best".
  const auto& methods = finding(all, "DIDF with").table;
  EXPECT_EQ(methods[1][0], "adaptive_indirect");
  EXPECT_EQ(methods.back()[0], "afc_known");
  EXPECT_EQ(methods.back()[3], "n/a");
  EXPECT_NE(finding(all, "DIDF with").evidence.find("best first in the table: adaptive_indirect"), std::string::npos)
      << finding(all, "DIDF with").evidence;
  EXPECT_EQ(finding(all, "Theorem 2").verdict, "mixed");
  EXPECT_NE(finding(all, "Theorem 2").evidence.find("chebyshev7 fails"), std::string::npos);
  EXPECT_NE(finding(all, "Theorem 2").evidence.find("3/4"), std::string::npos);
}

// A database that lacks a claim's evidence says so: only subtract rows cannot test the
// injection-sign contrast (they once made it print "fails"), one k cannot test a scaling
// theorem, one gain cannot test Example 2's printed gain.
TEST_F(ReportTest, ClaimsWithoutTheirEvidenceAreNotTested) {
  const std::string path = (dir_ / "partial.db").string();
  RunOptions options;
  options.threads = 2;
  run_sweep(parse_sweep_spec(R"([sweep]
name = "subtract-only"
scenario = "didf_ex1"
methods = ["didf"]
[fixed]
design = "manual"
injection = "subtract"
[grid]
kp = [-2.0, -100.0]
kq = [-1.0, -3.0]
zip = [["kp", "kq"]]
)", "subtract.toml"), path, options);
  run_sweep(parse_sweep_spec(R"([sweep]
name = "one-k"
scenario = "transient"
methods = ["scaled"]
[fixed]
base = "butterworth6"
scaling = "pulsatance"
k = 2.0
)", "one_k.toml"), path, options);
  run_sweep(parse_sweep_spec(R"([sweep]
name = "default-gain"
scenario = "didf_ex2"
methods = ["none"]
)", "ex2.toml"), path, options);
  const storage::Database db = storage::open_results_database_readonly(path);
  const std::vector<Finding> all = compute_findings(db);
  const Finding& sign = finding(all, "DIDF injection sign");
  EXPECT_EQ(sign.verdict, "not tested") << sign.evidence;
  EXPECT_NE(sign.evidence.find("Not tested: no points with injection = add and (kp, kq) = (-2, -1), nor injection = "
                               "add and (kp, kq) = (-100, -3)"),
            std::string::npos)
      << sign.evidence;
  const Finding& theorem = finding(all, "Theorem 1");
  EXPECT_EQ(theorem.verdict, "not tested") << theorem.evidence;
  EXPECT_NE(theorem.evidence.find("two or more k"), std::string::npos) << theorem.evidence;
  const Finding& gain = finding(all, "DIDF Example 2's printed gain");
  EXPECT_EQ(gain.verdict, "not tested") << gain.evidence;
  EXPECT_NE(gain.evidence.find("the printed kc = 50"), std::string::npos) << gain.evidence;
  EXPECT_EQ(finding(all, "Pendubot").verdict, "not tested");
}

// Example 2's printed gain can fail: the printed kc = 50 stored as stable, a stored
// gain on the wrong side of the limit, or a gain margin that puts the limit far from 11.
TEST_F(ReportTest, PrintedGainFailsOnFalseData) {
  {
    const storage::Database db = storage::open_results_database_readonly(db_);
    const std::vector<Finding> all = compute_findings(db);  // finding() refers into it
    const Finding& f = finding(all, "DIDF Example 2's printed gain");
    EXPECT_EQ(f.verdict, "holds") << f.evidence;
    EXPECT_NE(f.evidence.find("limit at kc = 10.7"), std::string::npos) << f.evidence;  // 5 x 10^(6.638/20)
  }
  const char* const falsifications[] = {
      "UPDATE results_disturbance SET status = 'ok' WHERE kc = 50 AND point_method = 'none'",
      "UPDATE results_disturbance SET status = 'ok' WHERE kc = 12 AND point_method = 'none'",
      "UPDATE results_disturbance SET gain_margin_db = gain_margin_db + 6 WHERE point_method = 'none' AND kc < 11",
  };
  for (const char* falsify : falsifications) {
    const std::string copy = (dir_ / "printed_gain_false.db").string();
    {
      storage::Database source = storage::open_results_database(db_);
      source.execute("PRAGMA wal_checkpoint(TRUNCATE)");
    }
    fs::copy_file(db_, copy, fs::copy_options::overwrite_existing);
    {
      storage::Database db = storage::open_results_database(copy);
      db.execute(falsify);
    }
    const storage::Database db = storage::open_results_database_readonly(copy);
    const std::vector<Finding> all = compute_findings(db);
    const Finding& f = finding(all, "DIDF Example 2's printed gain");
    EXPECT_EQ(f.verdict, "fails") << falsify << ": " << f.evidence;
  }
}

// Theorem 1's finding can fail: the same points with one overshoot moved by 0.01
// percentage points, or one settling time by 0.1 %, read "fails"; as stored they hold.
TEST_F(ReportTest, TheoremOneFailsOnFalseData) {
  const std::string copy = (dir_ / "theorem1_false.db").string();
  RunOptions options;
  options.threads = 1;
  run_sweep(load_sweep_spec(spec_path("cra_theorem1_family")), copy, options);
  {
    const storage::Database db = storage::open_results_database_readonly(copy);
    const std::vector<Finding> all = compute_findings(db);  // finding() refers into it
    const Finding& f = finding(all, "Theorem 1");
    EXPECT_EQ(f.verdict, "holds") << f.evidence;
    EXPECT_NE(f.evidence.find("7 points"), std::string::npos) << f.evidence;
    EXPECT_EQ(f.evidence.find("by at most 0 (exact) relative"), std::string::npos) << f.evidence;  // not all exact
  }
  for (const char* falsify : {"UPDATE results_transient SET overshoot_pct = overshoot_pct + 0.01 WHERE abs(k - 1.3) < 1e-9",
                              "UPDATE results_transient SET overshoot_pct = overshoot_pct - 0.01 WHERE abs(k - 1.3) < 1e-9; "
                              "UPDATE results_transient SET settling_time = settling_time * 1.001 WHERE abs(k - 3.1) < 1e-9"}) {
    storage::open_results_database(copy).execute(falsify);
    const storage::Database db = storage::open_results_database_readonly(copy);
    const std::vector<Finding> all = compute_findings(db);
    const Finding& f = finding(all, "Theorem 1");
    EXPECT_EQ(f.verdict, "fails") << falsify << ": " << f.evidence;
  }
}

// The injection-sign finding judges the boundary by the loop's exact crossing and the
// simulation's resonance together: "any unstable or large residual" no longer passes. False
// data read "fails": the designed add row cancelling (residual below the baseline), or
// diverging, or the manual add row completing.
TEST_F(ReportTest, InjectionSignFailsOnFalseData) {
  const std::string copy = (dir_ / "injection_false.db").string();
  RunOptions options;
  options.threads = 1;
  run_sweep(load_sweep_spec(spec_path("didf_ex1_time_responses")), copy, options);
  const auto verdict = [&] {
    const storage::Database db = storage::open_results_database_readonly(copy);
    const std::vector<Finding> all = compute_findings(db);  // finding() refers into it
    const Finding& f = finding(all, "DIDF injection sign");
    return f.verdict + ": " + f.evidence;
  };
  ASSERT_EQ(verdict().substr(0, 5), "holds") << verdict();
  EXPECT_NE(verdict().find("cross the imaginary axis at l = 1, 100 rad/s"), std::string::npos) << verdict();
  const std::string designed_add = " WHERE method = 'didf' AND injection = 'add' AND abs(kp + 2) < 1e-9";
  const std::string manual_add = " WHERE method = 'didf' AND injection = 'add' AND abs(kp + 100) < 1e-9";
  for (const std::string& falsify :
       {"UPDATE results_disturbance SET residual_amplitude = 0.5 * baseline_amplitude" + designed_add,
        "UPDATE results_disturbance SET status = 'diverged'" + designed_add,
        "UPDATE results_disturbance SET status = 'ok', residual_amplitude = 0.1" + manual_add}) {
    const std::string backup = copy + ".orig";
    fs::copy_file(copy, backup, fs::copy_options::overwrite_existing);
    storage::open_results_database(copy).execute(falsify);
    EXPECT_EQ(verdict().substr(0, 5), "fails") << falsify << "\n" << verdict();
    fs::copy_file(backup, copy, fs::copy_options::overwrite_existing);
  }
}

// Every row of Table 1 is held to its last printed digit: 0.4 of a unit more still holds
// (the stored -8.0104 against the printed -8.01 is 0.04 of one), 1.1 more fails, naming the row.
TEST_F(ReportTest, PendubotTableIsHeldToTheLastPrintedDigit) {
  const std::string copy = (dir_ / "pendubot_false.db").string();
  RunOptions options;
  options.threads = 1;
  run_sweep(load_sweep_spec(spec_path("pendubot_table1")), copy, options);
  const auto shifted = [&](double by) {
    storage::open_results_database(copy).execute(
        fmt::format("UPDATE results_pendubot SET k2 = k2 + {} WHERE linearization = 'mid' AND design = 'proposed'", by));
    const storage::Database db = storage::open_results_database_readonly(copy);
    const std::vector<Finding> all = compute_findings(db);  // finding() refers into it
    const Finding& f = finding(all, "Pendubot");
    return f.verdict + ": " + f.evidence;
  };
  EXPECT_EQ(shifted(0.0).substr(0, 5), "holds") << shifted(0.0);
  const std::string within = shifted(0.004);
  EXPECT_EQ(within.substr(0, 5), "holds") << within;
  const std::string off = shifted(0.007);  // 0.011 in all beyond the stored value
  EXPECT_EQ(off.substr(0, 5), "fails") << off;
  EXPECT_NE(off.find("off: mid proposed"), std::string::npos) << off;
}

// Deviations read as numbers for people: an exact invariance is "0 (exact)", not 0.00e+00.
TEST_F(ReportTest, ExactDeviationsReadAsExact) {
  const storage::Database db = storage::open_results_database_readonly(db_);
  const std::vector<Finding> all = compute_findings(db);  // finding() refers into it
  const Finding& theorem = finding(all, "Theorem 1");
  EXPECT_EQ(theorem.evidence.find("e+00"), std::string::npos) << theorem.evidence;
}

TEST_F(ReportTest, WritesHtmlMarkdownCsvAndFigureSources) {
  ReportOptions options = report_options(db_, "", (dir_ / "report").string(), "");
  const ReportSummary s = write_report(options);
  EXPECT_EQ(s.sweeps, 17);
  // Theorem 1's family is also drawn against k t, where the claim says the curves coincide.
  EXPECT_TRUE(fs::exists(dir_ / "report" / "figures" / "cra-theorem1-family-trace-y-normalised-time.gp"));
  EXPECT_GT(s.figures, 15);
  EXPECT_EQ(s.figures_missing, 0);
  const std::string html = read(s.html);
  const std::string md = read(s.markdown);
  EXPECT_NE(html.find("<h2 id=\"findings\">Findings</h2>"), std::string::npos);
  // A tabular finding is a table in both: inside its cell in HTML, after the list in Markdown.
  EXPECT_NE(html.find("<table class=\"evidence\"><tr><th>order</th><th>CRA overshoot (%)</th>"), std::string::npos);
  EXPECT_NE(md.find("| order | CRA overshoot \\(%\\) | CDM overshoot \\(%\\) |"), std::string::npos);
  EXPECT_NE(md.find("| --- | --- | --- | --- | --- | --- |\n| 3 |"), std::string::npos);
  EXPECT_NE(html.find("PARTIAL"), std::string::npos);  // pendubot-k-scaling: one shard of two
  EXPECT_NE(md.find("pendubot-k-scaling | pendubot | incomplete (partial) | 25 | 25 | 0 | 50"), std::string::npos);
  for (const char* stem : {"demo-didf-frequency-attenuation_db-vs-w_d", "pendubot-table1-trace-theta1-linearization_top",
                           "cra-theorem2-families-overshoot_pct-vs-k"}) {
    for (const char* ext : {".svg", ".dat", ".gp"}) {
      EXPECT_TRUE(fs::exists(dir_ / "report" / "figures" / (std::string(stem) + ext))) << stem << ext;
    }
    EXPECT_NE(md.find(std::string("figures/") + stem + ".svg"), std::string::npos);
  }
  // Every reproduced paper figure is there.
  const std::vector<std::pair<std::string, std::string>> reproductions = {
      {"DIDF Fig. 6-7", "didf-ex1-time-responses-trace-e-injection_subtract"},
      {"DIDF Fig. 6-7", "didf-ex1-time-responses-trace-c-injection_subtract"},
      {"DIDF Fig. 8-9", "didf-ex1-frequency-attenuation_db-vs-w_d"},
      {"DIDF Fig. 8-9", "didf-ex1-frequency-residual_amplitude-vs-w_d"},
      {"DIDF Fig. 8-9", "didf-ex1-low-high-frequency-trace-e"},
      {"Nyquist and -1/N", "didf-ex2-l-study-nyquist"},
      {"DIDF Fig. 10", "didf-ex2-l-study-root-locus-l"},
      {"DIDF Fig. 11", "didf-ex2-l-study-residual_amplitude-vs-l"},
      {"DIDF Fig. 12-13", "didf-ex2-adaptive-comparison-trace-e"},
      {"DIDF Fig. 12-13", "didf-ex2-adaptive-comparison-trace-w_hat"},
      {"CRA Fig. 1", "cra-theorem1-family-trace-y"},
      {"CRA Fig. 3-11", "cra-theorem2-families-trace-y-base_butterworth6"},
      {"CRA Fig. 3-11", "cra-theorem2-families-trace-y-base_chebyshev7"},
      {"CRA Fig. 3-11", "cra-theorem2-families-trace-y-base_arbitrary5"},
      {"CRA Fig. 3-11", "cra-theorem2-families-pole-map-base_chebyshev7"},
      {"CRA Fig. 3-11", "cra-theorem2-families-frequency-response-base_butterworth6"},
      {"CRA Fig. 3-11", "cra-theorem2-families-overshoot_pct-vs-k"},
      {"CRA Fig. 13-18", "pendubot-table1-trace-theta1-linearization_top"},
      {"CRA Fig. 13-18", "pendubot-table1-trace-theta2-linearization_mid"},
      {"CRA Fig. 13-18", "pendubot-table1-trace-u-linearization_top"},
      {"CRA Fig. 19", "pendubot-table1-coefficient-diagram"},
      {"CRA vs CDM", "cra-vs-cdm-orders-settling_time-vs-order"},
  };
  for (const auto& [paper, stem] : reproductions) {
    EXPECT_TRUE(fs::exists(dir_ / "report" / "figures" / (stem + ".svg"))) << paper << ": " << stem;
    EXPECT_NE(html.find("<figure id=\"" + stem + "\">"), std::string::npos) << paper << ": " << stem;
  }
  EXPECT_NE(html.find("<em>Paper:</em> DIDF paper, Fig. 10-11"), std::string::npos);
  // The CSV holds every stored point of its sweep.
  const std::string csv = read(dir_ / "report" / "csv" / "demo-didf-frequency.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 106);
  // A positive metric over more than two decades gets a log axis (the AFC's notch at w0
  // spans 1e-4 to 0.5); attenuation in dB (negative) and a metric within two decades stay linear.
  const std::string residual = read(dir_ / "report" / "figures" / "demo-didf-frequency-residual_amplitude-vs-w_d.gp");
  EXPECT_NE(residual.find("set logscale y"), std::string::npos);
  EXPECT_EQ(read(dir_ / "report" / "figures" / "demo-didf-frequency-attenuation_db-vs-w_d.gp").find("set logscale y"),
            std::string::npos);
  EXPECT_NE(html.find("log scale: the values span more than two decades"), std::string::npos);
  // The Bode plots end a decade beyond where the last curve leaves -60 dB (the chart shows
  // -80 dB), not a decade beyond the fastest pole: every block of the .dat stops there.
  {
    std::istringstream dat(read(dir_ / "report" / "figures" / "cra-theorem2-families-frequency-response-base_butterworth6.dat"));
    double w_max = 0.0, last_crossing = 0.0, block_crossing = 0.0;
    int blocks = 0;
    for (std::string line; std::getline(dat, line);) {
      if (line.empty() || line[0] == '#') {
        if (block_crossing > 0.0) last_crossing = std::max(last_crossing, block_crossing), ++blocks;
        block_crossing = 0.0;
        continue;
      }
      double w = 0.0, db = 0.0;
      std::istringstream(line) >> w >> db;
      w_max = std::max(w_max, w);
      if (db < -60.0 && block_crossing == 0.0) block_crossing = w;
    }
    if (block_crossing > 0.0) last_crossing = std::max(last_crossing, block_crossing), ++blocks;
    EXPECT_GE(blocks, 8);
    EXPECT_GT(last_crossing, 0.0);
    EXPECT_LE(w_max, 10.0 * last_crossing * (1.0 + 1e-9));
    EXPECT_GE(w_max, 9.0 * last_crossing);
  }
  // Theorem 2's four unrelated bases (poles decades apart) get a pole map each, not one.
  for (const char* base : {"ex1_4th", "butterworth6", "chebyshev7", "arbitrary5"}) {
    EXPECT_TRUE(fs::exists(dir_ / "report" / "figures" / (std::string("cra-theorem2-families-pole-map-base_") + base + ".svg")))
        << base;
  }
  EXPECT_FALSE(fs::exists(dir_ / "report" / "figures" / "cra-theorem2-families-pole-map.svg"));
  // Axes with units: a pole map's real part in 1/s, its imaginary part in rad/s.
  const std::string pole_script = read(dir_ / "report" / "figures" / "cra-theorem2-families-pole-map-base_butterworth6.gp");
  EXPECT_NE(pole_script.find("set xlabel 'Re s (1/s)'"), std::string::npos);
  EXPECT_NE(pole_script.find("set ylabel 'Im s (rad/s)'"), std::string::npos);
  // The pole maps' dotted grid (zeta rays, omega_n arcs) is drawn grey: no dashed stroke in
  // the background's white (gnuplot's SVG terminal strokes an `fs empty` object's border in
  // the background colour unless the object has a fill colour).
  for (const char* base : {"ex1_4th", "butterworth6", "chebyshev7", "arbitrary5"}) {
    const std::string svg = read(dir_ / "report" / "figures" / (std::string("cra-theorem2-families-pole-map-base_") + base + ".svg"));
    std::size_t dashed = 0;
    for (std::size_t at = svg.find("stroke-dasharray"); at != std::string::npos; at = svg.find("stroke-dasharray", at + 1)) {
      const std::size_t path = svg.rfind("<path", at);
      const std::string head = svg.substr(path, at - path);
      EXPECT_EQ(head.find("#FFFFFF"), std::string::npos) << base << ": " << head;
      EXPECT_EQ(head.find("'white'"), std::string::npos) << base << ": " << head;
      ++dashed;
    }
    EXPECT_GE(dashed, 2u) << base;  // the rays and at least one arc
  }
  // 6 orders x 4 tau, 24 curves: one panel per tau, colour and dash per order, one legend
  // of the 6 orders (each figure is drawn twice: for the screen and for print).
  const std::string family = read(dir_ / "report" / "figures" / "tau-order-trace-y.gp");
  const auto count = [](const std::string& text, const std::string& needle) {
    long n = 0;
    for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(family, "keyentry with"), 2 * 6) << family;
  EXPECT_EQ(count(family, "lw 1.5 notitle"), 2 * 24) << family;
  EXPECT_EQ(count(family, "set multiplot layout 2,2"), 2) << family;
  EXPECT_NE(family.find("set title '\xcf\x84=2.15443'"), std::string::npos) << family;  // tau, typeset
  EXPECT_NE(family.find("title 'order=8'"), std::string::npos) << family;
  // A method's curves name only what it reads: `none` has no kp, and its two runs (at
  // both kp) are one curve; the methods are told apart by dash, the coefficients by colour.
  const std::string injection_dat = read(dir_ / "report" / "figures" / "didf-ex1-time-responses-trace-e-injection_subtract.dat");
  EXPECT_EQ(count(injection_dat, "# method=none\n"), 1) << injection_dat.substr(0, 400);
  EXPECT_EQ(count(injection_dat, "# method=none, kp"), 0);
  EXPECT_EQ(count(injection_dat, "# method="), 5);
  const std::string injection_gp = read(dir_ / "report" / "figures" / "didf-ex1-time-responses-trace-e-injection_subtract.gp");
  EXPECT_NE(injection_gp.find("title 'didf\\_averaged'"), std::string::npos) << injection_gp;
  EXPECT_NE(injection_gp.find("title 'kp=-100, kq=-3'"), std::string::npos) << injection_gp;
  // Three designs x eight orders: small multiples, one panel per order on shared axes,
  // one legend naming each design once, every curve in the one .dat.
  const std::string multiples = read(dir_ / "report" / "figures" / "cra-vs-cdm-orders-trace-y.gp");
  EXPECT_NE(multiples.find("set multiplot layout 4,2 title 'Output y(t), one panel per order'"), std::string::npos)
      << multiples;
  EXPECT_EQ(count(multiples, "\nplot "), 2 * 9);  // eight panels and the legend's band, twice
  EXPECT_EQ(count(multiples, "set title 'order=10'"), 2);
  EXPECT_EQ(count(multiples, "keyentry with lines"), 2 * 3);
  EXPECT_EQ(count(multiples, "set yrange ["), 2 * 9);  // the panels' shared range, and the legend band's [0:1]
  const std::string multiples_dat = read(dir_ / "report" / "figures" / "cra-vs-cdm-orders-trace-y.dat");
  EXPECT_EQ(count(multiples_dat, "# design="), 24);
  // In each panel a method's dash and a rho's colour, the same in every panel: the legend
  // names both methods and both rho values (afc_fixed reads no rho: its own colour).
  const std::string facet = read(dir_ / "report" / "figures" / "facet-trace-e.gp");
  for (const char* entry : {"title 'afc\\_fixed'", "title 'didf'", "title '\xcf\x81=20'", "title '\xcf\x81=40'"}) {
    EXPECT_NE(facet.find(entry), std::string::npos) << entry << "\n" << facet;  // rho, typeset
  }
  EXPECT_EQ(count(facet, "keyentry with lines"), 2 * 4) << facet;
  // Twelve runs that differ in text axes only: all twelve drawn, each named.
  const std::string groups = read(dir_ / "report" / "figures" / "text-groups-trace-e.dat");
  EXPECT_EQ(count(groups, "# injection="), 12) << groups.substr(0, 300);
  // Failed points are drawn, not dropped: the injection figure lists the diverged runs.
  const std::string gp = read(dir_ / "report" / "figures" / "didf-ex1-time-responses-attenuation_db-vs-kp.gp");
  EXPECT_NE(gp.find("diverged: 2 point(s), at the top"), std::string::npos) << gp;
}

// The figure conventions over every figure of the report: the plot keeps at least half
// the width (half a column for small multiples) beside its legend, and no two series of
// one plot share colour, dash and (for points) marker.
TEST_F(ReportTest, EveryPlotKeepsHalfTheWidthAndNoTwoSeriesLookAlike) {
  const fs::path out = dir_ / "conventions";
  const ReportSummary s = write_report(report_options(db_, "", out.string(), ""));
  ASSERT_EQ(s.figures_missing, 0);
  // gnuplot's plot border: a closed rectangle M x0,y0 L x0,y1 L x1,y1 L x1,y0 L x0,y0 Z.
  const std::regex border(R"(d='M([\d.]+),([\d.]+) L\1,([\d.]+) L([\d.]+),\3 L\4,\2 L\1,\2 Z)");
  const std::regex view_box(R"~(viewBox="0 0 ([\d.]+) )~");
  const std::regex layout(R"(set multiplot layout \d+,(\d+))");
  const std::regex style(R"(with (\w+) lc rgb '(#[0-9A-Fa-f]{6})' dt (\S+)(?: pt (\d+))?)");
  int figures = 0, plots = 0, styled = 0;
  for (const auto& entry : fs::directory_iterator(out / "figures")) {
    if (entry.path().extension() != ".svg") continue;
    ++figures;
    const std::string svg = read(entry.path());
    const std::string gp = read(fs::path(entry.path()).replace_extension(".gp"));
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, view_box)) << entry.path();
    const double width = std::stod(m[1]);
    const double columns = std::regex_search(gp, m, layout) ? std::stod(m[1]) : 1.0;
    int borders = 0;
    // Equal axes in a panel are as wide as the panel's height allows: the rule is for a
    // legend beside the plot.
    const bool equal_axes_panels =
        gp.find("set multiplot") != std::string::npos && gp.find("set size ratio -1") != std::string::npos;
    for (auto b = std::sregex_iterator(svg.begin(), svg.end(), border); b != std::sregex_iterator(); ++b, ++borders) {
      if (equal_axes_panels) continue;
      EXPECT_GE(std::stod((*b)[4]) - std::stod((*b)[1]), 0.5 * width / columns) << entry.path();
    }
    EXPECT_GT(borders, 0) << entry.path();
    // Each plot command: its data series (not the legend's own entries or the white
    // "+ N more" line) all styled apart.
    for (std::size_t at = gp.find("\nplot "); at != std::string::npos; at = gp.find("\nplot ", at + 1)) {
      ++plots;
      std::set<std::string> styles;
      std::size_t line_start = at + 1;
      while (line_start < gp.size()) {
        const std::size_t line_end = gp.find('\n', line_start);
        const std::string line = gp.substr(line_start, line_end - line_start);
        if (line.find("keyentry") == std::string::npos && std::regex_search(line, m, style) && m[2] != "#FFFFFF") {
          const std::string key = m[2].str() + " " + m[3].str() + (m[1] == "lines" ? "" : " " + m[4].str());
          EXPECT_TRUE(styles.insert(key).second) << entry.path() << ": " << key;
          ++styled;
        }
        if (line.empty() || line.back() != '\\' || line_end == std::string::npos) break;
        line_start = line_end + 1;
      }
    }
  }
  EXPECT_EQ(figures, s.figures);
  EXPECT_GT(plots, figures);  // small multiples have a plot per panel
  EXPECT_GT(styled, 4 * figures) << styled;
}

// The reader chooses what a crowded figure keeps: --show narrows the figures, not the
// tables; a key no reported sweep varies is refused by name.
TEST_F(ReportTest, TheReaderChoosesWhichSeriesTheFiguresKeep) {
  ReportOptions options = report_options(db_, "tau-order", (dir_ / "shown").string(), "none");
  options.show = {"tau=1,10", "order=3,4"};
  const ReportSummary s = write_report(options);
  const std::string dat = read(dir_ / "shown" / "figures" / "tau-order-trace-y.dat");
  EXPECT_EQ(std::count(dat.begin(), dat.end(), '#'), 4) << dat.substr(0, 300);
  for (const char* curve : {"# order=3, tau=1\n", "# order=3, tau=10\n", "# order=4, tau=1\n", "# order=4, tau=10\n"}) {
    EXPECT_NE(dat.find(curve), std::string::npos) << curve;
  }
  EXPECT_NE(read(s.html).find("Figures show only the points with tau = 1, 10; order = 3, 4 (report --show)"),
            std::string::npos);
  const std::string csv = read(dir_ / "shown" / "csv" / "tau-order.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 25);  // header + all 24 points
  // A value no sweep has is refused with those it has, before anything is written.
  options.show = {"tau=3"};
  options.directory = (dir_ / "shown-nothing").string();
  try {
    (void)write_report(options);
    ADD_FAILURE() << "a --show value that matches nothing was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--show tau=3: no reported sweep has tau = 3 (it has: 1, 2.15"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "shown-nothing"));
  options.show = {"omega=1"};
  try {
    (void)write_report(options);
    ADD_FAILURE() << "an unknown --show key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--show omega: no reported sweep varies omega (they vary: design, order, tau)"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ReportTest, WithoutGnuplotTablesRemainAndMissingFiguresAreExplained) {
  ReportOptions options = report_options(db_, "pendubot-table1", (dir_ / "plain").string(), "none");
  const ReportSummary s = write_report(options);
  EXPECT_EQ(s.figures, 0);
  EXPECT_GT(s.figures_missing, 0);
  const std::string html = read(s.html);
  EXPECT_NE(html.find("not rendered: gnuplot is not installed"), std::string::npos);
  EXPECT_NE(html.find("<td>pendubot</td>"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "plain" / "figures" / "pendubot-table1-trace-u-linearization_mid.gp"));
  EXPECT_THROW(write_report(report_options(db_, "no-such-sweep", (dir_ / "x").string(), "none")), InputError);
}

// A results file from anyone: a grid description or a point's parameters nested 200,000
// levels deep (the recursive parser overflowed the stack), an axis without values (read
// out of bounds), axes that are numbers, a missing method_parameter, parameters that are
// not an object: each an InputError naming the file, the sweep and what is wrong.
TEST_F(ReportTest, MalformedGridsAndParametersAreInputErrorsNamingTheFileAndTheSweep) {
  const fs::path crafted = dir_ / "malformed.db";
  run_sweep(load_sweep_spec(spec_path("cra_theorem1_family")), crafted.string(), RunOptions{});
  const std::pair<const char*, const char*> cases[] = {
      {"UPDATE sweeps SET grid = printf('%.*c', 200000, '[')", "its grid description: JSON nested more than 32 levels"},
      {"UPDATE sweeps SET grid = json_remove(grid, '$.axes[0].values')", "axes[0] (key \"k\") has no \"values\" array"},
      {"UPDATE sweeps SET grid = json_set(grid, '$.axes', json('[1,2,3]'))", "axes[0] is not an object"},
      {"UPDATE sweeps SET grid = json_set(grid, '$.axes[0].values', json('[[1]]'))", "a value that is not a number"},
      {"UPDATE sweeps SET grid = json_remove(grid, '$.method_parameter')", "has no \"method_parameter\" string"},
      {"UPDATE sweeps SET grid = json_set(grid, '$.methods', json('[7]'))", "a method that is not a string"},
      {"UPDATE sweeps SET grid = 'not json'", "its grid description: not valid JSON"},
      {"UPDATE results_transient SET params = printf('%.*c', 200000, '{') WHERE row_id = (SELECT min(row_id) FROM "
       "results_transient)",
       "its parameters: JSON nested more than 32 levels"},
      {"UPDATE results_transient SET params = '[1, 2]' WHERE row_id = (SELECT min(row_id) FROM results_transient)",
       "its parameters: not a JSON object"},
  };
  for (const auto& [edit, message] : cases) {
    const fs::path copy = dir_ / "malformed-copy.db";
    fs::copy_file(crafted, copy, fs::copy_options::overwrite_existing);
    {
      storage::Database db(copy.string(), storage::Database::Mode::kReadWrite);
      db.execute(edit);
    }
    try {
      (void)write_report(report_options(copy.string(), "", (dir_ / "malformed").string(), "none"));
      ADD_FAILURE() << "no error for: " << edit;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(copy.string()), std::string::npos) << what;
      EXPECT_NE(what.find("cra-theorem1-family"), std::string::npos) << what;
      EXPECT_NE(what.find(message), std::string::npos) << edit << "\n" << what;
    }
    fs::remove_all(dir_ / "malformed");
  }
}

// A report writes only inside its folder: a csv/ that links elsewhere is refused, and a
// figure file that is a link is replaced, its target untouched.
TEST_F(ReportTest, LinksInsideTheReportFolderAreNotWrittenThrough) {
  const fs::path outside = dir_ / "outside";
  fs::create_directories(outside);
  const fs::path out = dir_ / "linked";
  fs::create_directories(out);
  fs::create_directory_symlink(outside, out / "csv");
  EXPECT_THROW(write_report(report_options(db_, "cra-theorem1-family", out.string(), "")), InputError);
  EXPECT_TRUE(fs::is_empty(outside));
  fs::remove(out / "csv");
  // A first report, then its SVG and log names made links to files outside.
  (void)write_report(report_options(db_, "cra-theorem1-family", out.string(), ""));
  const fs::path target = outside / "victim.txt";
  { std::ofstream(target) << "untouched"; }
  for (const char* name : {"cra-theorem1-family-pole-map.svg", "cra-theorem1-family-pole-map.pdf",
                           "cra-theorem1-family-pole-map.log"}) {
    fs::remove(out / "figures" / name);
    fs::create_symlink(target, out / "figures" / name);
  }
  (void)write_report(report_options(db_, "cra-theorem1-family", out.string(), ""));
  EXPECT_EQ(read(target), "untouched");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "figures" / "cra-theorem1-family-pole-map.svg")));
}

// A results file from anyone: a crafted sweep name is refused (it would have become a
// gnuplot command line and a path outside --out), a long valid one gets file names that
// exist, and a write that fails is an error naming the file, not exit 0.
TEST_F(ReportTest, CraftedFilesAreRefusedAndEveryLinkPointsToAWrittenFile) {
  const fs::path crafted = dir_ / "crafted.db";
  run_sweep(load_sweep_spec(spec_path("demo_cra_cdm_orders")), crafted.string(), RunOptions{});
  const auto rename_sweep = [&](const std::string& name) {
    storage::Database db(crafted.string(), storage::Database::Mode::kReadWrite);
    storage::Statement s = db.prepare("UPDATE sweeps SET name = ?");
    s.bind(1, name);
    s.run();
  };
  const fs::path victim = dir_ / "victim";
  for (const std::string& name : {std::string("a\nsystem(\"touch ") + (dir_ / "pwned").string() + "\")\n#",
                                  "../../" + victim.string(), std::string(".hidden")}) {
    rename_sweep(name);
    EXPECT_THROW(write_report(report_options(crafted.string(), "", (dir_ / "crafted").string(), "")), InputError) << name;
  }
  EXPECT_FALSE(fs::exists(dir_ / "pwned"));
  EXPECT_FALSE(fs::exists(victim.string() + ".csv"));

  rename_sweep(std::string(300, 'n'));
  const ReportSummary s = write_report(report_options(crafted.string(), "", (dir_ / "long").string(), ""));
  const std::string html = read(s.html);
  const std::regex link("(?:href|Data: <code>|script: <code>)=?\"?((?:csv|figures)/[^\"<]+)");
  int links = 0;
  for (auto m = std::sregex_iterator(html.begin(), html.end(), link); m != std::sregex_iterator(); ++m, ++links) {
    EXPECT_TRUE(fs::exists(dir_ / "long" / (*m)[1].str())) << (*m)[1].str();
  }
  EXPECT_GT(links, find_gnuplot().empty() ? 0 : 3);

  // index.html cannot be written (a directory of that name): exit-1 error naming it, and
  // no temporary file left behind.
  const fs::path blocked = dir_ / "blocked";
  (void)write_report(report_options(crafted.string(), "", blocked.string(), "none"));  // a report folder
  fs::remove(blocked / "index.html");
  fs::create_directories(blocked / "index.html" / "x");
  try {
    (void)write_report(report_options(crafted.string(), "", blocked.string(), "none"));
    FAIL() << "a failed write was not reported";
  } catch (const InputError&) {
    FAIL() << "a failed write is not bad input";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("index.html"), std::string::npos) << e.what();
  }
  for (const auto& entry : fs::recursive_directory_iterator(blocked)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

// --out into an earlier report replaces it: its files that the new report does not
// write are removed, nothing else is; a folder holding anything but a report is refused
// untouched; the manifest is read as untrusted.
TEST_F(ReportTest, ANewReportReplacesTheOldOneAndNothingElse) {
  const fs::path out = dir_ / "replaced";
  (void)write_report(report_options(db_, "", out.string(), "none"));
  const fs::path other_sweep_csv = out / "csv" / "demo-didf-frequency.csv";
  ASSERT_TRUE(fs::exists(other_sweep_csv));
  ASSERT_TRUE(fs::exists(out / ".ctrlsweep-report"));
  std::ofstream(out / "my-notes.txt") << "mine";
  std::ofstream(out / "figures" / "my-plot.svg") << "<svg/>";  // not listed: not the report's
  // A hostile manifest entry pointing outside the folder is ignored.
  std::ofstream(dir_ / "outside.csv") << "keep";
  std::ofstream(out / ".ctrlsweep-report", std::ios::app) << "../outside.csv\ncsv/../../outside.csv\n";
  const ReportSummary s = write_report(report_options(db_, "pendubot-table1", out.string(), "none"));
  EXPECT_EQ(s.sweeps, 1);
  EXPECT_FALSE(fs::exists(other_sweep_csv));  // the old report's, not written again
  EXPECT_TRUE(fs::exists(out / "csv" / "pendubot-table1.csv"));
  EXPECT_TRUE(fs::exists(out / "my-notes.txt"));
  EXPECT_TRUE(fs::exists(out / "figures" / "my-plot.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "outside.csv"));
  for (const auto& entry : fs::directory_iterator(out / "figures")) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.rfind("pendubot-table1", 0) == 0 || name == "my-plot.svg") << name;
  }

  // A folder with someone's files in it and no report: refused, nothing written.
  const fs::path foreign = dir_ / "foreign";
  fs::create_directories(foreign);
  std::ofstream(foreign / "thesis.tex") << "\\documentclass{article}";
  try {
    (void)write_report(report_options(db_, "", foreign.string(), "none"));
    FAIL() << "a foreign folder was written into";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no ctrlsweep report"), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(foreign), fs::directory_iterator()), 1);
  // A report from before the manifest is recognised by its index.html.
  fs::remove(out / ".ctrlsweep-report");
  EXPECT_NO_THROW((void)write_report(report_options(db_, "pendubot-table1", out.string(), "none")));
  // Narrow screens: the page declares its viewport.
  EXPECT_NE(read(out / "index.html").find("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"),
            std::string::npos);
}

// A stop request ends the report between files: complete files only, no index.html.
TEST_F(ReportTest, AStopRequestLeavesOnlyCompleteFiles) {
  ReportOptions options = report_options(db_, "", (dir_ / "stopped").string(), "none");
  int polls = 0;
  options.stop_requested = [&polls] { return ++polls > 3; };
  EXPECT_THROW(write_report(options), ReportInterrupted);
  EXPECT_FALSE(fs::exists(dir_ / "stopped" / "index.html"));
  for (const auto& entry : fs::recursive_directory_iterator(dir_ / "stopped")) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

TEST_F(ReportTest, LoadsInHeadlessChromiumWithEveryFigureDrawn) {
  const fs::path out = dir_ / "browser";
  const ReportSummary s = write_report(report_options(db_, "", out.string(), ""));
  ASSERT_GT(s.figures, 0);
  const fs::path screenshot = fs::path(CTRLSWEEP_BINARY_DIR) / "report_screenshot.png";
  fs::remove(screenshot);
  const std::string url = "file://" + fs::absolute(out / "index.html").string();
  // Its own profile directory and no /dev/shm: CI containers have neither a writable
  // HOME nor a large shared-memory mount to rely on.
  const std::string flags = "--headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage --hide-scrollbars "
                            "--enable-logging=stderr --log-level=0 --window-size=1100,2400 --user-data-dir=" +
                            (dir_ / "chromium-profile").string();
  const std::string dom_file = (dir_ / "dom.html").string(), log_file = (dir_ / "chromium.log").string();
  ASSERT_EQ(std::system(("chromium " + flags + " --dump-dom '" + url + "' > " + dom_file + " 2> " + log_file).c_str()), 0)
      << read(log_file);
  const std::string dom = read(dom_file);
  EXPECT_NE(dom.find("render check: " + std::to_string(s.figures) + " of " + std::to_string(s.figures) +
                     " figures rendered"),
            std::string::npos)
      << dom.substr(dom.find("render check"), 80);
  const std::string log = read(log_file);
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << log;
  ASSERT_EQ(std::system(("chromium " + flags + " --screenshot=" + screenshot.string() + " '" + url + "' > /dev/null 2>&1").c_str()), 0);
  ASSERT_TRUE(fs::exists(screenshot));
  EXPECT_GT(fs::file_size(screenshot), 50'000u);  // a page of tables and plots, not a blank one
  // One figure of each kind, screenshot on its own into the test output for a reader.
  const fs::path shots = fs::path(CTRLSWEEP_BINARY_DIR) / "report_figures";
  fs::remove_all(shots);
  fs::create_directories(shots);
  const std::vector<std::pair<std::string, std::string>> kinds = {
      {"pole-map", "demo-cra-cdm-orders-pole-map"},
      {"nyquist", "didf-ex2-l-study-nyquist"},
      {"root-locus", "didf-ex2-l-study-root-locus-l"},
      {"bode", "cra-theorem2-families-frequency-response-base_butterworth6"},
      {"coefficient-diagram", "pendubot-table1-coefficient-diagram"},
      {"step-family", "tau-order-trace-y"},
      {"small-multiples", "cra-vs-cdm-orders-trace-y"},
      {"heat-map", "tau-order-overshoot_pct-map-cra"},
      {"trace", "pendubot-table1-trace-u-linearization_top"},
  };
  for (const auto& [kind, figure] : kinds) {
    const fs::path svg = out / "figures" / (figure + ".svg");
    ASSERT_TRUE(fs::exists(svg)) << kind << ": " << svg;
    const fs::path png = shots / (kind + ".png");
    const std::string size = kind == "pole-map" || kind == "nyquist" || kind == "root-locus" ? "700,660"
                             : kind == "small-multiples"                                     ? "880,1330"
                             : kind == "bode" || kind == "coefficient-diagram"               ? "880,720"
                                                                                             : "880,500";
    ASSERT_EQ(std::system(("chromium " + flags + " --window-size=" + size + " --screenshot=" + png.string() + " 'file://" +
                           fs::absolute(svg).string() + "' > /dev/null 2>&1")
                              .c_str()),
              0)
        << kind;
    EXPECT_GT(fs::file_size(png), 10'000u) << kind;
  }
}

}  // namespace
}  // namespace ctrlsweep::reports
