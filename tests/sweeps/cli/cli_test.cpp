// End-to-end tests of the CLI contract: JSON keys, tables, exit codes.
#include <sys/wait.h>

#include <cstdio>
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/exit_codes.hpp"

namespace ctrlsweep::cli {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(std::vector<std::string> args) {
  args.insert(args.begin(), "ctrlsweep");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

nlohmann::json json_of(const CliRun& r) {
  EXPECT_EQ(r.code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(Cli, AnalyzeStepJsonHasTheSpecKeysAtTopLevel) {
  const auto j = json_of(run({"analyze", "step", "--den", "1,2,4", "--num", "4", "--json"}));
  for (const char* key : {"rise_time", "settling_time", "transient_time", "overshoot_pct",
                          "undershoot_pct", "peak", "peak_time", "settling_min", "settling_max",
                          "bandwidth", "resonant_peak_db", "monotone_magnitude", "poles",
                          "max_real_part", "min_damping_ratio", "stable"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // zeta = 0.5: overshoot = 100 exp(-pi zeta / sqrt(1 - zeta^2)) = 16.303 %.
  EXPECT_NEAR(j["overshoot_pct"].get<double>(), 16.3033, 1e-3);
  EXPECT_EQ(j["poles"].size(), 2u);
  EXPECT_EQ(j["poles"][0].size(), 2u);  // complex as [re, im]
  EXPECT_EQ(j["step_path"], "modal");  // distinct poles
  // A double pole takes the clustered partial fractions.
  const auto repeated = json_of(run({"analyze", "step", "--den", "1,2,1", "--json"}));
  EXPECT_EQ(repeated["step_path"], "clustered");
  EXPECT_GT(repeated["step_samples"].get<int>(), 16);
}

TEST(Cli, AnalyzeStepWithoutNumeratorIsAllPoleWithUnitDcGain) {
  const auto j = json_of(run({"analyze", "step", "--den", "0.01154,0.08877,0.3593,0.909,1", "--json"}));
  EXPECT_NEAR(j["final_value"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["numerator"], nlohmann::json::array({1.0}));
}

TEST(Cli, DesignPendubotJsonGivesEightDesigns) {
  const auto j = json_of(run({"design", "pendubot", "--json"}));
  ASSERT_EQ(j.size(), 8u);
  for (const auto& o : j) {
    for (const char* key : {"linearization", "design", "polynomial", "poles", "gain",
                            "overshoot_pct", "settling_time", "peak_u", "control_energy"}) {
      EXPECT_TRUE(o.contains(key)) << key;
    }
    EXPECT_EQ(o["gain"].size(), 4u);
    EXPECT_LT(o["max_relative_pole_error"].get<double>(), 1e-6);
  }
  EXPECT_EQ(j[0]["linearization"], "top");
  EXPECT_EQ(j[0]["design"], "dominant");
  EXPECT_NEAR(j[0]["gain"][0].get<double>(), -10.20, 0.01);
}

TEST(Cli, DesignCraCdmAndScale) {
  const auto cra = json_of(run({"design", "cra", "--order", "4", "--alpha", "2.45", "--tau", "1", "--json"}));
  EXPECT_NEAR(cra["polynomial"][0].get<double>(), 0.0063, 5e-5);
  EXPECT_NEAR(cra["alpha"][0].get<double>(), 2.45, 1e-12);
  const auto cdm = json_of(run({"design", "cdm", "--order", "4", "--tau", "1", "--json"}));
  EXPECT_NEAR(cdm["monic_polynomial"][1].get<double>(), 10.0, 1e-10);
  EXPECT_EQ(cdm["gamma_above_limits"], nlohmann::json::array({true, true, true}));
  const auto scaled = json_of(run({"design", "scale", "--poly", "1,3,3,1", "--k", "2",
                                   "--mode", "pulsatance", "--json"}));
  EXPECT_NEAR(scaled["scaled"]["rise_time"].get<double>() * 2.0,
              scaled["original"]["rise_time"].get<double>(), 1e-9);
}

TEST(Cli, TablesByDefault) {
  const CliRun r = run({"design", "pendubot"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("proposed"), std::string::npos);
  const CliRun c = run({"compare", "cra-cdm", "--min-order", "3", "--max-order", "4"});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("cdm"), std::string::npos);
}

TEST(Cli, SimulateExampleOneBaseline) {
  const auto j = json_of(run({"simulate", "didf_ex1", "--set", "method=none", "--json"}));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_NEAR(j["residual_amplitude"].get<double>(), 0.4472, 0.001 * 0.4472);
  for (const char* key : {"baseline_amplitude", "attenuation_db", "peak_error", "convergence_time",
                          "effort_rms", "w_hat_final", "steps", "rhs_evaluations"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

TEST(Cli, SimulateWritesATraceCsv) {
  const std::string path = ::testing::TempDir() + "ctrlsweep_trace_test.csv";
  std::remove(path.c_str());
  const CliRun r = run({"simulate", "didf_ex1", "--set", "method=afc_known", "--trace", path});
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream file(path);
  std::string header, line;
  std::getline(file, header);
  EXPECT_EQ(header, "t,e,y,u,c,d,w_hat");
  int rows = 0;
  double last_t = -1.0;
  while (std::getline(file, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    EXPECT_GT(t, last_t);
    last_t = t;
    ++rows;
  }
  // t = 0, then floor(T / dt) + 1 grid points ending at the horizon, dt = period / 32.
  EXPECT_EQ(rows, 2 + static_cast<int>(std::floor(1.0 / (2 * 3.141592653589793 / 100 / 32))));
  EXPECT_NEAR(last_t, 1.0, 1e-12);
  std::remove(path.c_str());
}

// --check-l says whether its fit measured one mode: near the crossing (add, l = 1.02) the
// fit is reliable and matches the real-shifter root; with subtract the record is the
// dither's aliased ripple, and the fit says so.
TEST(Cli, DesignDidfCheckSaysWhetherItsFitIsReliable) {
  const auto add = json_of(run({"design", "didf", "--scenario", "didf_ex1", "--injection", "add", "--check-l", "1.02", "--json"}));
  const auto& near = add["prediction_check"][0];
  EXPECT_TRUE(near["fit_reliable"].get<bool>());
  EXPECT_NEAR(near["simulated_growth_rate"].get<double>(), near["real_root"][0].get<double>(),
              2e-3 * std::abs(near["real_root"][0].get<double>()));
  const auto subtract = json_of(run({"design", "didf", "--scenario", "didf_ex1", "--check-l", "1.02", "--json"}));
  EXPECT_FALSE(subtract["prediction_check"][0]["fit_reliable"].get<bool>());
  EXPECT_NE(run({"design", "didf", "--scenario", "didf_ex1", "--check-l", "1.02"}).out.find("fit unreliable"),
            std::string::npos);
}

TEST(Cli, DesignDidfAndScenarios) {
  const auto d = json_of(run({"design", "didf", "--scenario", "didf_ex1", "--json"}));
  EXPECT_NEAR(d["n_d"][0].get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(d["n_d"][1].get<double>(), -1.0, 1e-12);
  const auto s = json_of(run({"scenarios", "--json"}));
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0]["name"], "loop");
  EXPECT_EQ(s[2]["name"], "didf_ex2");
  EXPECT_EQ(s[3]["name"], "transient");
  EXPECT_EQ(s[3]["family"], "transient");
  EXPECT_EQ(s[3]["method_parameter"], "design");
  EXPECT_EQ(s[4]["name"], "controller_design");
  EXPECT_EQ(s[4]["family"], "transient");
  EXPECT_EQ(s[5]["name"], "pendubot");
  bool has_plant = false;
  for (const auto& p : s[0]["parameters"]) {
    if (p["name"] == "plant") {
      has_plant = true;
      EXPECT_EQ(p["type"], "expression");
    }
  }
  EXPECT_TRUE(has_plant);
  bool has_kc = false;
  for (const auto& p : s[2]["parameters"]) {
    has_kc |= p["name"] == "kc";
    EXPECT_TRUE(p.contains("description"));
  }
  EXPECT_TRUE(has_kc);
}

struct BadInput {
  std::vector<std::string> args;
  std::string message;
};

// Readable test names in ctest and in failure messages.
void PrintTo(const BadInput& b, std::ostream* os) {
  for (const auto& a : b.args) *os << a << ' ';
}

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoWithAClearMessage) {
  const CliRun r = run(GetParam().args);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("ctrlsweep: error: ", 0), 0u) << r.err;  // every error reads the same
  EXPECT_TRUE(r.out.empty());
}

// A usage error names the command that refused it, with its usage line and where its
// help is.
TEST(Cli, UsageErrorsShowTheUsageOfTheCommandThatRefusedThem) {
  const CliRun order = run({"design", "cra", "--order", "x"});
  EXPECT_EQ(order.code, kExitBadInput);
  EXPECT_NE(order.err.find("\nUsage: ctrlsweep design cra [OPTIONS]"), std::string::npos) << order.err;
  EXPECT_NE(order.err.find("Run 'ctrlsweep design cra --help' for every option, its default and an example."),
            std::string::npos)
      << order.err;
  const CliRun missing = run({"run"});
  EXPECT_EQ(missing.code, kExitBadInput);
  EXPECT_NE(missing.err.find("ctrlsweep: error: spec is required\nUsage: ctrlsweep run [OPTIONS] spec"),
            std::string::npos)
      << missing.err;
  const CliRun none = run({});
  EXPECT_NE(none.err.find("Run 'ctrlsweep --help' for the commands."), std::string::npos) << none.err;
  const CliRun extra = run({"status", "--db", "x.db", "--bogus"});
  EXPECT_EQ(extra.code, kExitBadInput);
  EXPECT_NE(extra.err.find("--bogus"), std::string::npos) << extra.err;
  EXPECT_NE(extra.err.find("Usage: ctrlsweep status"), std::string::npos) << extra.err;
}

// Splits an example line into words (double quotes group; no other shell syntax).
std::vector<std::string> example_words(std::string_view line) {
  std::vector<std::string> words;
  std::string word;
  bool quoted = false, any = false;
  for (const char c : line) {
    if (c == '"') {
      quoted = !quoted;
      any = true;
    } else if (c == ' ' && !quoted) {
      if (any) words.push_back(word);
      word.clear();
      any = false;
    } else {
      word += c;
      any = true;
    }
  }
  if (any) words.push_back(word);
  return words;
}

// Every command's help ends with an example of that command; the examples that need
// no files run as written.
TEST(Cli, EveryCommandHelpShowsAnExampleAndTheSelfContainedOnesRun) {
  const std::vector<std::string> paths = {"",         "design",          "design cra",   "design cdm",
                                          "design scale", "design pendubot", "design didf", "compare",
                                          "compare cra-cdm", "analyze",     "analyze step", "scenarios",
                                          "simulate", "run",             "status",       "query",
                                          "merge",    "report",          "completion"};
  for (const std::string& path : paths) {
    std::vector<std::string> args = example_words(path);
    args.push_back("--help");
    const CliRun help = run(args);
    ASSERT_EQ(help.code, 0) << path;
    const std::string_view example = command_example(path);
    ASSERT_FALSE(example.empty()) << path;
    EXPECT_NE(help.out.find("Example:\n  " + std::string(example)), std::string::npos) << path << "\n" << help.out;
    EXPECT_NE(example.find("ctrlsweep " + path), std::string::npos) << example;
  }
  for (const std::string path : {"design cra", "design cdm", "design scale", "design pendubot", "design didf",
                                 "compare cra-cdm", "analyze step", "scenarios"}) {
    std::vector<std::string> words = example_words(command_example(path));
    words.erase(words.begin());  // "ctrlsweep"
    const CliRun r = run(words);
    EXPECT_EQ(r.code, 0) << command_example(path) << "\n" << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadInput{{"analyze", "step", "--den", "1,a,2"}, "--den: entry 2 ('a') is not a number"},
        // Orders beyond the specs' limit are refused at once (order 70 ran for minutes).
        BadInput{{"design", "cra", "--order", "70"}, "--order 70: the design order must lie in 2..20"},
        BadInput{{"design", "cdm", "--order", "50"}, "--order 50: the design order must lie in 2..20"},
        BadInput{{"compare", "cra-cdm", "--max-order", "40"}, "--max-order 40: the design order must lie in 2..20"},
        BadInput{{"analyze", "step", "--den", ""}, "--den: empty coefficient list"},
        BadInput{{"analyze", "step", "--den", "0,1,2"}, "leading coefficient is zero"},
        BadInput{{"analyze", "step", "--den", "1,-1,2"}, "not asymptotically stable"},
        BadInput{{"analyze", "step", "--den", "1,1", "--num", "1,1,1"}, "improper"},
        BadInput{{"design", "cra", "--order", "1"}, "CRA needs order >= 2"},
        BadInput{{"design", "cra", "--order", "four"}, "--order"},
        BadInput{{"design", "cdm", "--order", "4", "--gamma", "2.5,2"}, "needs 3 stability indices"},
        BadInput{{"design", "scale", "--poly", "1,2,1", "--k", "-1"}, "k must be positive"},
        BadInput{{"design", "scale", "--poly", "1,2,1", "--k", "2", "--mode", "time"}, "unknown scaling 'time'"},
        BadInput{{"design", "frobnicate"}, "unknown command 'frobnicate' for 'ctrlsweep design' (commands: cra, cdm"},
        BadInput{{"design", "crx"}, "unknown command 'crx' for 'ctrlsweep design' (commands: cra, cdm, scale, "
                                     "pendubot, didf); did you mean 'cra'?"},
        BadInput{{"simulate", "didf_ex2", "--set", "kc=50"}, "unstable_nominal"},
        BadInput{{"simulate", "didf_ex1", "--set", "w_d=-1"}, "w_d = -1: must be > 0"},
        BadInput{{"simulate", "didf_ex1", "--set", "bogus=1"}, "unknown parameter 'bogus'"},
        BadInput{{"simulate", "didf_ex1", "--set", "l=0", "--set", "method=didf"}, "l = 0"},
        BadInput{{"simulate", "didf_ex1", "--set", "A_d=nan"}, "not finite"},
        BadInput{{"simulate", "didf_ex1", "--set", "method"}, "expected key=value"},
        BadInput{{"simulate", "nowhere"}, "unknown scenario 'nowhere'"},
        BadInput{{}, "ctrlsweep: error: A subcommand is required"},
        BadInput{{"desing", "cra"}, "ctrlsweep: error: unknown command 'desing' (commands: design, compare"},
        BadInput{{"desing", "cra"}, "completion); did you mean 'design'?"},
        BadInput{{"design", "cra", "--order", "x"}, "ctrlsweep: error: Could not convert: --order = x"},
        // Hostile numbers and files: bad input (exit 2), not a failure further in.
        BadInput{{"design", "pendubot", "--reference", "inf"}, "'inf' is not a finite number"},
        BadInput{{"design", "cra", "--order", "4", "--tau", "nan"}, "'nan' is not a finite number"},
        BadInput{{"simulate", "didf_ex1", "--set", "w_d=90", "--set", "w_d=110"}, "--set w_d: given twice"},
        BadInput{{"simulate", "didf_ex1", "--set", "w_d=1e308"}, "w_d = 1e308: must be <= 1000000"},
        BadInput{{"simulate", "didf_ex1", "--set", "horizon=1e5", "--set", "w_d=1e5", "--set", "w0=1e5"},
                 "at most 1e+07 are allowed: shorten the horizon"},
        BadInput{{"simulate", "didf_ex1", "--set", "max_steps=1e300"}, "max_steps = 1e300: must be <= 1000000000"},
        BadInput{{"run", "spec.toml", "--threads", "2147483647"}, "--threads: '2147483647' is out of range: 0 to 1024"},
        BadInput{{"run", "spec.toml", "--threads", "abc"}, "--threads: 'abc' is not a whole number"},
        // An option a command lacks is named as such, with the closest one it has.
        BadInput{{"--bogus"}, "ctrlsweep: error: unknown option '--bogus' for 'ctrlsweep'"},
        BadInput{{"run", "spec.toml", "--thread", "2"},
                 "unknown option '--thread' for 'ctrlsweep run'; did you mean '--threads'?"},
        BadInput{{"design", "cra", "--ordr=4"}, "unknown option '--ordr' for 'ctrlsweep design cra'; did you mean '--order'?"},
        BadInput{{"run", "spec.toml", "--log-interval", "nan"}, "'nan' is not a finite number"},
        BadInput{{"run", "/dev/zero", "--check"}, "/dev/zero: not a regular file"},
        // A mistyped value of an option with a fixed set of values: the closest one named.
        BadInput{{"design", "scale", "--poly", "1,2,1", "--k", "2", "--mode", "ratoi"},
                 "unknown scaling 'ratoi' (expected ratio or pulsatance); did you mean 'ratio'?"},
        BadInput{{"design", "didf", "--scenario", "didf_ex1", "--injection", "subtrct"},
                 "unknown injection 'subtrct' (expected subtract or add); did you mean 'subtract'?"},
        BadInput{{"query", "--db", "x.db", "--format", "tabel", "SELECT 1"},
                 "unknown format 'tabel' (expected table, csv or json); did you mean 'table'?"},
        BadInput{{"simulate", "didf_ex1", "--set", "method=dldf"}, "did you mean 'didf'?"},
        // An option that means nothing without another one is refused, not ignored.
        BadInput{{"run", "spec.toml", "--no-estimate"}, "--no-estimate requires --check"},
        BadInput{{"merge", "--out", "never-written.db", "/nonexistent/shard.db"},
                 "merge: shard '/nonexistent/shard.db': no such file"}));

// Only the command named on the line gets its option tree; the others must still be
// listed by --help, and each one's own help must show its options.
TEST(Cli, HelpListsEveryCommandAndEachCommandBuildsItsOwnOptions) {
  const CliRun top = run({"--help"});
  ASSERT_EQ(top.code, 0);
  for (const char* name : {"design", "compare", "analyze", "scenarios", "simulate", "run", "status", "query",
                           "merge", "report"}) {
    EXPECT_NE(top.out.find(std::string("\n  ") + name + " "), std::string::npos) << name;
  }
  EXPECT_NE(run({"design", "--help"}).out.find("didf"), std::string::npos);
  EXPECT_NE(run({"run", "--help"}).out.find("--threads"), std::string::npos);
  EXPECT_NE(run({"report", "--help"}).out.find("--gnuplot"), std::string::npos);
  const CliRun version = run({"--version"});
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out, "ctrlsweep 0.1.0\n");
  // The same text where the parser handles the flag (the bare --version skips it).
  const CliRun parsed = run({"--version", "--help"});
  EXPECT_EQ(parsed.code, 0);
  EXPECT_EQ(parsed.out, version.out);
}

// The real binary, for the process exit status.
int exit_status(const std::string& args) {
  const std::string command = std::string(CTRLSWEEP_BINARY) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CliProcess, ExitCodes) {
  EXPECT_EQ(exit_status("design pendubot --json"), 0);
  EXPECT_EQ(exit_status("analyze step --den 1,x"), 2);
  EXPECT_EQ(exit_status("analyze step --den 1,0,1"), 2);
  EXPECT_EQ(exit_status("--no-such-flag"), 2);
  EXPECT_EQ(exit_status("--help"), 0);
}

}  // namespace
}  // namespace ctrlsweep::cli
