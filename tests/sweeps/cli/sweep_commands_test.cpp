// `ctrlsweep run/status/query/merge` as processes: exit codes, a malformed spec leaves
// the database untouched, SIGKILL and SIGINT in the middle of a sweep and the same
// command completes it with the results of an uninterrupted run, and the README's
// example queries run in the stock sqlite3 shell and in Python's sqlite3 module.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/sweeps/process_test_support.hpp"

namespace ctrlsweep {
namespace {

namespace fs = std::filesystem;

using testing_support::Output;
using testing_support::shell;

std::string ctrlsweep(const std::string& args) { return std::string(CTRLSWEEP_BINARY) + " " + args; }

using SweepCommands = testing_support::ScratchDirectoryTest;

// ~1 s on two threads: dithered DIDF runs of 4 s at 101 frequencies (long enough that
// the first batch commits, after 0.5 s, well before the run ends).
const char* kSpec = R"([sweep]
name = "kill-me"
scenario = "didf_ex1"
methods = ["didf", "afc_fixed"]
[grid]
w_d = { linspace = [60.0, 140.0, 101] }
[solver]
horizon = 4.0
integrator = "dopri5"  # integrated, not the exact paths: long enough to be killed midway
)";

const char* kMetrics =
    "SELECT point_key, method, w_d, residual_amplitude, attenuation_db, peak_error, ise, iae, convergence_time, "
    "effort_rms, status FROM v_disturbance ORDER BY point_key";

TEST_F(SweepCommands, MalformedSpecExitsTwoAndLeavesTheDatabaseUnchanged) {
  const std::string spec = write("good.toml", kSpec);
  const std::string db = path("r.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + db + " --quiet --shard 0/20")).code, 0);
  ASSERT_EQ(shell("sqlite3 " + db + " 'PRAGMA wal_checkpoint(TRUNCATE)'").code, 0);
  const std::string before = read(db);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"l = 0.0", ":6: fixed.l: l = 0: must be > 0"},
      {"colour = 2", ":6: fixed.colour: unknown parameter 'colour'"},
      {"[grid]\nw_d = { linspace = [150.0, 50.0, 11] }", ":7: grid.w_d: reversed range"},
  };
  for (const auto& [tail, expected] : cases) {
    std::string text = kSpec;
    text.replace(text.find("[grid]"), std::string::npos, "[fixed]\n" + tail + "\n");
    if (tail.rfind("[grid]", 0) == 0) text = std::string(kSpec).substr(0, std::string(kSpec).find("[grid]")) + "\n" + tail + "\n";
    const std::string bad = write("bad.toml", text);
    const Output r = shell(ctrlsweep("run " + bad + " --db " + db));
    EXPECT_EQ(r.code, 2) << r.text;
    EXPECT_NE(r.text.find(bad + expected), std::string::npos) << r.text;
    EXPECT_EQ(read(db), before) << tail;
  }
  // A bad spec never creates the database either.
  EXPECT_EQ(shell(ctrlsweep("run " + path("bad.toml") + " --db " + path("new.db"))).code, 2);
  EXPECT_FALSE(fs::exists(path("new.db")));
  EXPECT_EQ(shell(ctrlsweep("run " + path("missing.toml") + " --db " + db)).code, 2);
}

// An l axis under designed coefficients is warned about by --check and by run, and
// changes nothing: the run goes on.
TEST_F(SweepCommands, AnAxisThatChangesNoResultIsWarnedAboutNotRefused) {
  const std::string spec = write("l.toml", R"([sweep]
name = "l-axis"
scenario = "didf_ex1"
methods = ["didf"]
[grid]
l = [0.5, 1.0, 2.0]
)");
  const Output check = shell(ctrlsweep("run " + spec + " --check"));
  EXPECT_EQ(check.code, 0) << check.text;
  EXPECT_NE(check.text.find("ctrlsweep: warning: " + spec + ":6: grid.l: with design = math"), std::string::npos)
      << check.text;
  const Output run = shell(ctrlsweep("run " + spec + " --db " + path("l.db") + " --quiet"));
  EXPECT_EQ(run.code, 0) << run.text;
  EXPECT_NE(run.text.find("grid.l: with design = math"), std::string::npos) << run.text;
  EXPECT_EQ(shell("sqlite3 " + path("l.db") + " 'SELECT count(DISTINCT residual_amplitude) FROM v_disturbance'").text,
            "1\n");
}

// run --check --db: the file's view of the spec before anything runs (a different grid
// under the name is the run's own error, exit 2, nothing written), what is stored and
// what can be copied, and an estimate with a timed sample of every method.
TEST_F(SweepCommands, CheckAgainstTheDatabaseReportsConflictsStoredAndReusablePoints) {
  const auto frequency_spec = [&](const std::string& name, int frequencies) {
    return write(name + ".toml", "[sweep]\nname = \"" + name +
                                     "\"\nscenario = \"didf_ex1\"\nmethods = [\"none\", \"didf_averaged\"]\n"
                                     "[solver]\nhorizon = 0.5\n[grid]\nw_d = { linspace = [50.0, 150.0, " +
                                     std::to_string(frequencies) + "] }\n");
  };
  const std::string coarse = frequency_spec("ex1-w21", 21), db = path("check.db");
  const Output absent = shell(ctrlsweep("run " + coarse + " --check --db " + db));
  EXPECT_EQ(absent.code, 0) << absent.text;
  EXPECT_NE(absent.text.find(db + ": no such file yet; the run creates the schema and computes all 42 points"), std::string::npos)
      << absent.text;
  EXPECT_FALSE(fs::exists(db));  // --check writes nothing

  ASSERT_EQ(shell(ctrlsweep("run " + coarse + " --db " + db + " --quiet --shard 0/2")).code, 0);
  ASSERT_EQ(shell("sqlite3 " + db + " 'PRAGMA wal_checkpoint(TRUNCATE)'").code, 0);
  const std::string before = read(db);
  const Output resumed = shell(ctrlsweep("run " + coarse + " --check --db " + db));
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_NE(resumed.text.find("sweep ex1-w21 is in the file (same grid: the run resumes it); 21 already stored, "
                              "0 can be copied from other sweeps of the file, 21 to compute"),
            std::string::npos)
      << resumed.text;

  // The same name with another grid: the run's error, reported by --check.
  std::string changed = read(coarse);
  changed.replace(changed.find("21] }"), 5, "41] }");
  const std::string conflicting = write("conflicting.toml", changed);
  const Output conflict = shell(ctrlsweep("run " + conflicting + " --check --db " + db));
  EXPECT_EQ(conflict.code, 2) << conflict.text;
  EXPECT_NE(conflict.text.find("ctrlsweep: error: sweep 'ex1-w21' in " + db + " has a different grid"), std::string::npos)
      << conflict.text;
  EXPECT_EQ(conflict.text.find(": OK"), std::string::npos) << conflict.text;

  // Under a new name the extended grid reuses the stored half of the coarse one.
  const Output extended = shell(ctrlsweep("run " + frequency_spec("ex1-w41", 41) + " --check --db " + db));
  EXPECT_EQ(extended.code, 0) << extended.text;
  EXPECT_NE(extended.text.find("sweep ex1-w41 is new to the file; 0 already stored, 21 can be copied from other sweeps "
                               "of the file, 61 to compute"),
            std::string::npos)
      << extended.text;
  EXPECT_EQ(read(db), before);  // nothing written by any check
  // The estimate: both methods sampled, their points to compute listed, a wall time.
  for (const std::string method : {"none", "didf_averaged"}) {
    EXPECT_TRUE(std::regex_search(extended.text, std::regex("\n" + method + " +[0-9]+ +[1-9][0-9]* +[0-9.e-]+ ")))
        << method << "\n" << extended.text;
  }
  EXPECT_TRUE(std::regex_search(extended.text, std::regex("expected wall time on [0-9]+ threads?: [0-9.e-]+ s")))
      << extended.text;
  // The same facts as JSON, for scripts that size a job by the estimate.
  const Output as_json = shell(ctrlsweep("run " + path("ex1-w41.toml") + " --check --json --db " + db));
  ASSERT_EQ(as_json.code, 0) << as_json.text;
  const nlohmann::json check = nlohmann::json::parse(as_json.text);
  EXPECT_EQ(check["sweep"], "ex1-w41");
  EXPECT_EQ(check["total_points"], 82);
  EXPECT_EQ(check["file"]["state"], "new_sweep");
  EXPECT_EQ(check["file"]["stored"], 0);
  EXPECT_EQ(check["file"]["reusable"], 21);
  EXPECT_EQ(check["file"]["to_compute"], 61);
  ASSERT_EQ(check["estimate"]["methods"].size(), 2u);
  EXPECT_EQ(check["estimate"]["methods"][1]["method"], "didf_averaged");
  EXPECT_EQ(check["estimate"]["to_compute"], 61);
  EXPECT_GT(check["estimate"]["wall_seconds"].get<double>(), 0.0);
  EXPECT_EQ(read(db), before);
  // And the run does what the check said.
  const Output run = shell(ctrlsweep("run " + path("ex1-w41.toml") + " --db " + db + " --json --quiet"));
  ASSERT_EQ(run.code, 0) << run.text;
  EXPECT_NE(run.text.find("\"reused\": 21"), std::string::npos) << run.text;
  EXPECT_NE(run.text.find("\"computed\": 61"), std::string::npos) << run.text;
  const Output status = shell(ctrlsweep("status --db " + db + " --json"));
  EXPECT_NE(status.text.find("\"reused\": 21"), std::string::npos) << status.text;
  const Output done = shell(ctrlsweep("run " + path("ex1-w41.toml") + " --check --db " + db));
  EXPECT_EQ(done.code, 0) << done.text;
  EXPECT_NE(done.text.find("82 already stored, 0 can be copied from other sweeps of the file, 0 to compute\n"
                           "nothing to compute"),
            std::string::npos)
      << done.text;
  // An empty file is one the run creates the schema in, as it does in a new one.
  const std::string empty = write("empty.db", "");
  const Output fresh = shell(ctrlsweep("run " + coarse + " --check --no-estimate --db " + empty));
  EXPECT_EQ(fresh.code, 0) << fresh.text;
  EXPECT_NE(fresh.text.find(empty + ": an empty file; the run creates the schema and computes all 42 points"),
            std::string::npos)
      << fresh.text;
  EXPECT_EQ(shell(ctrlsweep("run " + coarse + " --db " + empty + " --quiet")).code, 0);
}

TEST_F(SweepCommands, KilledAndInterruptedSweepsResumeToTheUninterruptedResult) {
  const std::string spec = write("spec.toml", kSpec);
  const std::string reference = path("reference.db"), db = path("killed.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + reference + " --quiet")).code, 0);
  const std::string expected = shell(ctrlsweep("query --db " + reference + " --format csv \"" + kMetrics + "\"")).text;

  // SIGKILL once the first batch is committed (what was committed survives), then SIGINT
  // and SIGTERM, which stop cleanly with exit 130.
  for (int sig : {SIGKILL, SIGINT, SIGTERM}) {
    const pid_t child = fork();
    if (child == 0) {
      execl(CTRLSWEEP_BINARY, CTRLSWEEP_BINARY, "run", spec.c_str(), "--db", db.c_str(), "--quiet", nullptr);
      _exit(127);
    }
    if (sig == SIGKILL) {
      EXPECT_TRUE(testing_support::wait_until_points_stored(db, 30.0));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    kill(child, sig);
    int status = 0;
    waitpid(child, &status, 0);
    if (sig == SIGKILL) {
      EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0));
      // Its status stays "running" in the file; status sees the process is gone (unless
      // a loaded machine let the run finish before the signal landed).
      if (WIFSIGNALED(status)) {
        const Output after_kill = shell(ctrlsweep("status --db " + db + " --json"));
        if (after_kill.text.find("\"status\": \"finished\"") == std::string::npos) {
          EXPECT_NE(after_kill.text.find("\"status\": \"stale\""), std::string::npos) << after_kill.text;
        }
      }
    } else if (WIFEXITED(status)) {
      EXPECT_TRUE(WEXITSTATUS(status) == 130 || WEXITSTATUS(status) == 0) << WEXITSTATUS(status);
    }
  }
  const Output status = shell(ctrlsweep("status --db " + db));
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_NE(status.text.find("kill-me"), std::string::npos);
  const Output resumed = shell(ctrlsweep("run " + spec + " --db " + db + " --quiet"));
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_EQ(shell(ctrlsweep("query --db " + db + " --format csv \"" + kMetrics + "\"")).text, expected);
  const Output counts = shell(ctrlsweep("query --db " + db + " --format csv \"SELECT count(*), count(DISTINCT "
                                        "point_index) FROM points\""));
  EXPECT_EQ(counts.text, "count(*),count(DISTINCT point_index)\n202,202\n");
  const Output again = shell(ctrlsweep("run " + spec + " --db " + db + " --json --quiet"));
  EXPECT_NE(again.text.find("\"computed\": 0"), std::string::npos) << again.text;

  // Two shards in separate files, merged: the same results, once each.
  const std::string a = path("a.db"), b = path("b.db"), merged = path("merged.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + a + " --quiet --shard 0/2")).code, 0);
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + b + " --quiet --shard 1/2")).code, 0);
  const Output merge = shell(ctrlsweep("merge --out " + merged + " " + a + " " + b + " " + a));
  EXPECT_EQ(merge.code, 0) << merge.text;
  EXPECT_NE(merge.text.find("202 points added, 101 already present"), std::string::npos) << merge.text;
  EXPECT_EQ(shell(ctrlsweep("query --db " + merged + " --format csv \"" + kMetrics + "\"")).text, expected);
  EXPECT_EQ(shell(ctrlsweep("run " + spec + " --db " + a + " --shard 2/2")).code, 2);
}

// Two first runs of one spec into one new file (14 of 20 used to fail with "table sweeps
// already exists" or "database is locked"): both exit 0, one result per point.
TEST_F(SweepCommands, TwoConcurrentFirstRunsBothSucceedWithOneResultPerPoint) {
  const std::string spec = write("spec.toml", kSpec);
  for (int trial = 0; trial < 5; ++trial) {
    const std::string db = path("race" + std::to_string(trial) + ".db");
    const std::string run = ctrlsweep("run " + spec + " --db " + db + " --quiet --threads 1 --shard 0/40");
    const Output both = shell("(" + run + " & p1=$!; " + run + " & p2=$!; wait $p1; a=$?; wait $p2; b=$?; " +
                              "echo \"exits $a $b\")");
    EXPECT_NE(both.text.find("exits 0 0"), std::string::npos) << both.text;
    const Output counts = shell(ctrlsweep("query --db " + db + " --format csv \"SELECT count(*), count(DISTINCT "
                                          "point_index) FROM points\""));
    EXPECT_EQ(counts.text, "count(*),count(DISTINCT point_index)\n6,6\n") << both.text;
  }
}

TEST_F(SweepCommands, QueryRefusesWritesAndFormatsResults) {
  const std::string spec = write("spec.toml", kSpec);
  const std::string db = path("r.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + db + " --quiet --shard 0/50")).code, 0);
  for (const char* sql : {"DELETE FROM results_disturbance", "DROP TABLE sweeps", "ATTACH DATABASE 'x.db' AS x",
                          "PRAGMA journal_mode = DELETE"}) {
    const Output r = shell(ctrlsweep("query --db " + db + " \"" + sql + "\""));
    EXPECT_EQ(r.code, 2) << sql;
    EXPECT_NE(r.text.find("query is read-only: refusing"), std::string::npos) << r.text;
  }
  const Output json = shell(ctrlsweep("query --db " + db + " --format json \"SELECT method, w_d FROM v_disturbance "
                                      "ORDER BY w_d LIMIT 1\""));
  EXPECT_EQ(json.text, "[\n  {\"method\":\"didf\",\"w_d\":60.0}\n]\n");
  // A blob and text that is not UTF-8 still give one valid JSON document (it printed "["
  // and then failed).
  const Output blob = shell(ctrlsweep("query --db " + db + " --format json \"SELECT x'00ff' AS b, "
                                      "CAST(x'ff' AS TEXT) AS t\""));
  EXPECT_EQ(blob.code, 0) << blob.text;
  EXPECT_EQ(blob.text, "[\n  {\"b\":\"X'00FF'\",\"t\":\"\xef\xbf\xbd\"}\n]\n");
  EXPECT_EQ(shell(ctrlsweep("query --db " + path("none.db") + " \"SELECT 1\"")).code, 2);
}

// A results file from anyone: text in it (a sweep's name with a window-title and a
// clear-screen sequence, a host that is not UTF-8, a description that is a formula) is
// shown by `status` and `query` with every control character visible, as valid JSON, and
// as CSV a spreadsheet opens as text.
TEST_F(SweepCommands, StatusAndQueryPrintNoControlCharactersOrFormulasFromTheFile) {
  const std::string spec = write("spec.toml", R"([sweep]
name = "plain"
scenario = "transient"
methods = ["cra"]
[grid]
order = [3, 4]
)");
  const std::string db = path("r.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + db + " --quiet")).code, 0);
  ASSERT_EQ(shell("sqlite3 " + db + " \"UPDATE sweeps SET name = 'evil' || char(27) || ']2;pwned' || char(7) || "
                  "char(27) || '[2J' || char(155), host = CAST(x'ff41' AS TEXT), description = '=1+1'\"")
                .code,
            0);
  const auto raw_controls = [](const std::string& text) {
    return text.find('\x1b') != std::string::npos || text.find('\x07') != std::string::npos ||
           text.find("\xc2\x9b") != std::string::npos;
  };
  const Output status = shell(ctrlsweep("status --db " + db));
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_FALSE(raw_controls(status.text)) << status.text;
  EXPECT_NE(status.text.find("evil\\x1B]2;pwned\\x07\\x1B[2J\\u009B"), std::string::npos) << status.text;
  const Output json = shell(ctrlsweep("status --db " + db + " --json"));
  ASSERT_EQ(json.code, 0) << json.text;
  const nlohmann::json parsed = nlohmann::json::parse(json.text);
  EXPECT_EQ(parsed[0]["host"], "\xef\xbf\xbd" "A");
  EXPECT_EQ(parsed[0]["sweep"], "evil\x1b]2;pwned\x07\x1b[2J\xc2\x9b");  // JSON escapes them itself
  for (const char* format : {"table", "csv"}) {
    const Output q = shell(ctrlsweep(std::string("query --db ") + db + " --format " + format +
                                     " \"SELECT name, host, description, 1.5 AS x, -2 AS n FROM sweeps\""));
    EXPECT_EQ(q.code, 0) << q.text;
    EXPECT_FALSE(raw_controls(q.text)) << format << ": " << q.text;
    if (std::string(format) == "csv") {
      EXPECT_NE(q.text.find(",'=1+1,1.5,-2\n"), std::string::npos) << q.text;  // the text defused, the numbers not
    }
  }
  // Papercuts of the same commands: a column named by an SQL keyword gets the hint to
  // quote it; a --gnuplot that is not there is an error before anything is written.
  const Output order = shell(ctrlsweep("query --db " + db + " \"SELECT order FROM v_transient\""));
  EXPECT_EQ(order.code, 2) << order.text;
  EXPECT_NE(order.text.find("order is an SQL keyword: to name the column, quote it as \"order\""), std::string::npos)
      << order.text;
  const Output report = shell(ctrlsweep("report --db " + db + " --out " + path("report") + " --gnuplot /nonexistent/gp"));
  EXPECT_EQ(report.code, 2) << report.text;
  EXPECT_NE(report.text.find("--gnuplot /nonexistent/gp: no such executable file"), std::string::npos) << report.text;
  EXPECT_FALSE(fs::exists(path("report")));
}

TEST_F(SweepCommands, ReadmeQueriesRunInTheSqliteShellAndPython) {
  // A database with every family, then each ```sql block of the README.
  const std::string db = path("readme.db");
  const std::string specs = std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/specs/";
  for (const char* spec : {"demo_didf_frequency.toml", "demo_cra_cdm_orders.toml", "pendubot_table1.toml"}) {
    const Output r = shell(ctrlsweep("run " + specs + spec + " --db " + db + " --quiet"));
    ASSERT_EQ(r.code, 0) << spec << ": " << r.text;
  }
  const std::string readme = read(std::string(CTRLSWEEP_SOURCE_DIR) + "/README.md");
  const std::regex block("```sql\n([\\s\\S]*?)```");
  int queries = 0;
  for (std::sregex_iterator it(readme.begin(), readme.end(), block), end; it != end; ++it) {
    const std::string sql = (*it)[1].str();
    const std::string file = write("q" + std::to_string(queries) + ".sql", sql);
    const Output cli = shell("sqlite3 -bail " + db + " < " + file);
    EXPECT_EQ(cli.code, 0) << sql << "\n" << cli.text;
    EXPECT_EQ(cli.text.find("Error"), std::string::npos) << sql << "\n" << cli.text;
    const Output py = shell("/usr/bin/python3 -c \"import sqlite3, sys; c = sqlite3.connect('file:" + db +
                            "?mode=ro', uri=True); rows = c.execute(open('" + file +
                            "').read()).fetchall(); print(len(rows)); sys.exit(0 if rows else 3)\"");
    EXPECT_EQ(py.code, 0) << sql << "\n" << py.text;
    ++queries;
  }
  EXPECT_GE(queries, 5);
}

TEST_F(SweepCommands, ModelErrorsExitTwoNamingTheExpressionAndWriteNothing) {
  const std::string base = R"spec([sweep]
name = "own"
scenario = "loop"
methods = ["none"]
[fixed]
plant = "PLANT"
controller = "CONTROLLER"
w_d = 2.0
horizon = 40.0
)spec";
  const auto run_with = [&](const std::string& plant, const std::string& controller, const std::string& extra) {
    std::string text = base + extra;
    text.replace(text.find("PLANT"), 5, plant);
    text.replace(text.find("CONTROLLER"), 10, controller);
    const std::string spec = write("model.toml", text);
    fs::remove(path("model.db"));
    const Output r = shell(ctrlsweep("run " + spec + " --db " + path("model.db")));
    EXPECT_FALSE(fs::exists(path("model.db"))) << r.text;
    return r;
  };
  struct Case {
    std::string plant, controller, extra, words;
  };
  const std::vector<Case> cases = {
      {"wn^2/(s^2+2*zta*wn*s+wn^2)", "1", "zeta = 0.5\nwn = 2.0\n",
       "model.toml:6: fixed.plant: plant \"wn^2/(s^2+2*zta*wn*s+wn^2)\": position 13: unknown name 'zta'"},
      {"1/(s+1", "1", "", "position 7: "},
      {"s^2/(s+1)", "1", "", "plant G(s) must be strictly proper"},
      {"(s+1)/(s+2)", "1", "", "algebraic loop"},
      {"1/(a-a)", "1", "a = 1.0\n", "plant \"1/(a-a)\": position 2: division by zero"},
      {"1/(s+1)", "k/(s-s)", "k = 1.0\n", "controller \"k/(s-s)\": position 2: division by zero"},
      {"1/(s+1)", "1", "gain = 2.0\n", "no model expression uses it"},
      {"2s/(s+1)", "1", "", "write 2*s"},
  };
  for (const Case& c : cases) {
    const Output r = run_with(c.plant, c.controller, c.extra);
    EXPECT_EQ(r.code, 2) << c.plant << ": " << r.text;
    EXPECT_NE(r.text.find(c.words), std::string::npos) << c.plant << " / " << c.controller << ": " << r.text;
  }
}

TEST_F(SweepCommands, YourOwnSystemExamplesRunAndTheirReadmeQueriesAnswer) {
  const std::string db = path("own.db");
  const std::string specs = std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/specs/";
  for (const char* spec : {"hdd_servo_runout.toml", "hdd_servo_runout_sampled.toml", "dc_motor_position_design.toml"}) {
    const Output r = shell(ctrlsweep("run " + specs + spec + " --db " + db + " --quiet"));
    ASSERT_EQ(r.code, 0) << spec << ": " << r.text;
  }
  const std::string readme = read(std::string(CTRLSWEEP_SOURCE_DIR) + "/README.md");
  const auto begin = readme.find("## Your own system");
  const auto end = readme.find("\n## ", begin + 1);
  ASSERT_NE(begin, std::string::npos);
  const std::string section = readme.substr(begin, end - begin);
  const std::regex query("ctrlsweep query --db results.db \"([^\"]*)\"");
  int queries = 0;
  for (std::sregex_iterator it(section.begin(), section.end(), query), stop; it != stop; ++it) {
    const std::string file = write("own" + std::to_string(queries) + ".sql", (*it)[1].str());
    const Output r = shell(ctrlsweep("query --db " + db + " --format csv \"$(cat " + file + ")\""));
    EXPECT_EQ(r.code, 0) << r.text;
    EXPECT_GT(std::count(r.text.begin(), r.text.end(), '\n'), 3) << r.text;
    ++queries;
  }
  EXPECT_EQ(queries, 2);
  // What the HDD spec's comment says of its loop: crossover near 2,500 rad/s with about
  // 55 degrees of phase margin at the nominal gain, no phase crossover.
  const Output margins = shell(ctrlsweep(
      "query --db " + db + " --format csv \"SELECT DISTINCT CAST(round(phase_margin_deg) AS INTEGER), CAST(round(gain_crossover_frequency / 100) * 100 AS INTEGER), "
      "gain_margin_db IS NULL FROM v_disturbance AS d JOIN v_points AS p USING (sweep, point_index) WHERE "
      "d.sweep = 'hdd-servo-runout' AND json_extract(p.parameters, '$.kg') = 1\""));
  EXPECT_NE(margins.text.find("55,2500,1"), std::string::npos) << margins.text;
  // The sampled spec: 32 distinct (kg, w_d) pairs inside their ranges, for each method.
  const Output drawn = shell(ctrlsweep(
      "query --db " + db + " --format csv \"SELECT count(DISTINCT p.grid_values), min(json_extract(p.parameters, "
      "'$.kg')) >= 0.8, max(json_extract(p.parameters, '$.kg')) <= 1.2 FROM v_points AS p WHERE p.sweep = "
      "'hdd-servo-runout-sampled' AND p.method = 'none'\""));
  EXPECT_NE(drawn.text.find("32,1,1"), std::string::npos) << drawn.text;

  // The same drawn values and point keys on every run, at any thread count, in shards.
  const std::string spec = specs + "hdd_servo_runout_sampled.toml";
  const std::string one = path("one.db"), shards = path("shards.db");
  ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + one + " --threads 1 --quiet")).code, 0);
  for (const char* shard : {"0/3", "1/3", "2/3"}) {
    ASSERT_EQ(shell(ctrlsweep("run " + spec + " --db " + shards + " --threads 2 --quiet --shard " + shard)).code, 0);
  }
  const std::string keys = "query --format csv --db {} \"SELECT point_index, point_key, grid_values FROM v_points WHERE "
                           "sweep = 'hdd-servo-runout-sampled' ORDER BY point_index\"";
  const auto listing = [&](const std::string& file) {
    std::string command = keys;
    command.replace(command.find("{}"), 2, file);
    return shell(ctrlsweep(command)).text;
  };
  const std::string reference = listing(db);
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 129) << reference;
  EXPECT_EQ(listing(one), reference);
  EXPECT_EQ(listing(shards), reference);
}

}  // namespace
}  // namespace ctrlsweep
