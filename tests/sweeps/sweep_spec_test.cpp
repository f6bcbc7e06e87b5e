// Spec validation: every mistake is reported with file, line and key before
// anything runs; a valid spec expands to the grid it describes.
#include "sweeps/sweep_spec.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <ostream>

#include <gtest/gtest.h>

#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_identity.hpp"
#include "tests/sweeps/spec_test_support.hpp"

namespace ctrlsweep {
namespace {

const char* kValid = R"(
[sweep]
name = "ex1"
scenario = "didf_ex1"
methods = ["none", "didf"]

[fixed]
l = 1.0

[grid]
w_d = { linspace = [50.0, 150.0, 3] }
)";

std::string error_of(const std::string& text) { return testing::spec_error(text); }

// Replaces the first occurrence of `from` in the valid spec.
std::string edited(const std::string& from, const std::string& to) { return testing::replaced(kValid, from, to); }

TEST(SweepSpec, ValidSpecExpandsMethodsOutermost) {
  const SweepSpec spec = parse_sweep_spec(kValid, "spec.toml");
  const PointGrid grid(spec);
  ASSERT_EQ(grid.size(), 6);
  EXPECT_EQ(grid.point(0).method, "none");
  EXPECT_EQ(grid.point(0).values.number("w_d"), 50.0);
  EXPECT_EQ(grid.point(1).values.number("w_d"), 100.0);
  EXPECT_EQ(grid.point(2).values.number("w_d"), 150.0);
  EXPECT_EQ(grid.point(3).method, "didf");
  EXPECT_EQ(grid.point(3).values.number("l"), 1.0);
  EXPECT_EQ(grid.point(4).params_json, R"({"method":"didf","w_d":100})");
}

struct BadCase {
  std::string from, to, expected;  // expected: a prefix "spec.toml:LINE: key: ..." fragment
};

// Readable test names in ctest and in failure messages.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.expected; }

class MalformedSpec : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedSpec, NamesFileLineAndKey) {
  const BadCase& c = GetParam();
  const std::string message = error_of(edited(c.from, c.to));
  EXPECT_NE(message.find(c.expected), std::string::npos) << "message: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedSpec,
    ::testing::Values(
        BadCase{"l = 1.0", "l = 1.0\nbogus = 3", "spec.toml:9: fixed.bogus: unknown parameter 'bogus' for scenario didf_ex1"},
        BadCase{"[grid]", "[grids]", "spec.toml:10: grids: unknown table (known: sweep, fixed, solver, grid, traces); did you mean 'grid'?"},
        BadCase{"l = 1.0", "injecton = \"add\"", "spec.toml:8: fixed.injecton: unknown parameter 'injecton' for scenario didf_ex1; did you mean 'injection'?"},
        BadCase{"scenario = \"didf_ex1\"", "scenario = \"transeint\"", "sweep.scenario: unknown scenario 'transeint'; did you mean 'transient'?"},
        BadCase{"name = \"ex1\"", "name = \"ex1\"\nmethod = [\"didf\"]", "sweep.method: unknown key (known: name, scenario, methods, description); did you mean 'methods'?"},
        BadCase{"name = \"ex1\"", "name = \"ex1\"\ncolour = 1", "spec.toml:4: sweep.colour: unknown key"},
        BadCase{"l = 1.0", "l = \"one\"", "spec.toml:8: fixed.l: expected a number, got a string"},
        BadCase{"l = 1.0", "injection = 3", "spec.toml:8: fixed.injection: expected one of \"subtract\", \"add\", got an integer"},
        BadCase{"l = 1.0", "l = -1.0", "spec.toml:8: fixed.l: l = -1: must be > 0"},
        BadCase{"[50.0, 150.0, 3]", "[150.0, 50.0, 3]", "spec.toml:11: grid.w_d: reversed range: start 150 > stop 50"},
        BadCase{"[50.0, 150.0, 3]", "[50.0, 50.0, 3]", "spec.toml:11: grid.w_d: empty range"},
        BadCase{"[50.0, 150.0, 3]", "[50.0, 150.0, 1]", "spec.toml:11: grid.w_d: linspace count must be >= 2"},
        BadCase{"w_d = { linspace = [50.0, 150.0, 3] }", "w_d = []", "spec.toml:11: grid.w_d: empty list of values"},
        BadCase{"w_d = { linspace = [50.0, 150.0, 3] }", "w_d = [50, 60, 50.0]", "spec.toml:11: grid.w_d: value 50 appears twice"},
        BadCase{"w_d = { linspace = [50.0, 150.0, 3] }", "w_d = [50, -60]", "spec.toml:11: grid.w_d: w_d = -60: must be > 0"},
        BadCase{"scenario = \"didf_ex1\"", "scenario = \"didf_ex3\"", "spec.toml:4: sweep.scenario: unknown scenario 'didf_ex3'"},
        BadCase{"[\"none\", \"didf\"]", "[\"none\", \"dfid\"]", "spec.toml:5: sweep.methods: method = 'dfid': expected one of"},
        BadCase{"[\"none\", \"didf\"]", "[\"none\", \"ddif\"]", "method = 'ddif': expected one of none, didf, didf_averaged, afc_known, afc_fixed, adaptive_indirect, adaptive_pll; did you mean 'didf'?"},
        BadCase{"[\"none\", \"didf\"]", "[]", "spec.toml:5: sweep.methods: expected a non-empty array"},
        BadCase{"[\"none\", \"didf\"]", "[\"none\", \"none\"]", "spec.toml:5: sweep.methods: 'none' is listed twice"},
        BadCase{"name = \"ex1\"\n", "", "spec.toml:2: sweep.name: required key is missing"},
        BadCase{"l = 1.0", "l = 1.0\nmethod = \"didf\"", "spec.toml:9: fixed.method: the method comes from [sweep].methods"},
        BadCase{"l = 1.0", "w_d = 100.0", "spec.toml:11: grid.w_d: also set in [fixed]/[solver]"},
        BadCase{"[grid]", "[solver]\nhorizon = 0.0\n[grid]", "spec.toml:11: solver.horizon: horizon = 0: must be > 0"},
        BadCase{"[grid]", "[solver]\nl = 2.0\n[grid]", "spec.toml:11: solver.l: unknown solver option"},
        BadCase{"[grid]", "[traces]\nkeep = \"some\"\n[grid]", "spec.toml:11: traces.keep: 'some': expected none, all or first:N"},
        BadCase{"w_d = { linspace", "w_d = { linspce", "spec.toml:11: grid.w_d: an axis table must be"},
        BadCase{"l = 1.0", "l = 1.0\nl = 2.0", "spec.toml:9: TOML:"},
        // A string left open: said so, not "unescaped control characters".
        BadCase{"scenario = \"didf_ex1\"", "scenario = \"didf_ex1", "spec.toml:4: TOML: unterminated string: the '\"'"},
        BadCase{"w_d = { linspace = [50.0, 150.0, 3] }",
                "kp = [-1, -2]\nkq = [-1]\nzip = [[\"kp\", \"kq\"]]",
                "spec.toml:13: grid.zip: zipped axes must have equal lengths"},
        BadCase{"l = 1.0", "l = 1.0\ndesign = \"manual\"",
                "spec.toml:5: sweep.methods: method = didf at grid point 3"},
        // Hostile sizes and numbers: refused when the spec is read, not by bad_alloc later.
        BadCase{"[50.0, 150.0, 3]", "[50.0, 150.0, 2000000]", "grid.w_d: linspace count 2000000 is larger than 1000000"},
        BadCase{"[50.0, 150.0, 3]", "[50.0, 1e999, 3]", "spec.toml:11: TOML: Error while parsing floating-point"},
        BadCase{"[50.0, 150.0, 3]", "[50.0, 1e12, 3]", "grid.w_d: w_d = 500000000025: must be <= 1000000 rad/s"},
        BadCase{"w_d = { linspace = [50.0, 150.0, 3] }",
                "w_d = { linspace = [50.0, 150.0, 100000] }\nrho = { linspace = [1.0, 40.0, 100000] }",
                "the grid has more than 4294967296 points (2 methods x 100000 x 100000)"},
        BadCase{"[grid]", "[solver]\nhorizon = 1e9\n[grid]", "solver.horizon: horizon = 1e+09: must be <= 1000000 s"},
        BadCase{"name = \"ex1\"", "name = \"..\"", "spec.toml:3: sweep.name: \"..\": use letters"},
        BadCase{"name = \"ex1\"", "name = \"a\\nb\"", "sweep.name: \"a\\nb\": use letters"},
        // Inputs on which toml++ 3.3 asserts or reaches __builtin_unreachable (found by the
        // mutation fuzzer under the sanitizers): refused before toml++ sees them.
        BadCase{"[grid]", "[\rgrid]", "spec.toml:10: TOML: control character U+000D"},
        BadCase{"l = 1.0", "\xc6\xb5 = 5.0", "spec.toml:8: TOML: a non-ASCII character outside a string or comment"},
        BadCase{"[grid]", "[{grid]", "spec.toml:10: TOML:"}));

// An axis that cannot change a result is a warning, not an error: the DIDF dither
// amplitude under designed coefficients (they scale as 1/l^2), not under design = manual.
TEST(SweepSpec, AnAxisADesignCancelsIsWarnedAbout) {
  const SweepSpec designed = parse_sweep_spec(edited("w_d = { linspace = [50.0, 150.0, 3] }", "l = [0.5, 1, 2]")
                                                  .replace(std::string(kValid).find("l = 1.0"), 7, "w_d = 100.0"),
                                              "spec.toml");
  ASSERT_EQ(designed.warnings.size(), 1u);
  EXPECT_EQ(designed.warnings[0].rfind("spec.toml:11: grid.l: with design = math kp and kq are designed for each l", 0),
            0u)
      << designed.warnings[0];
  const SweepSpec manual = parse_sweep_spec(
      edited("w_d = { linspace = [50.0, 150.0, 3] }", "l = [0.5, 1, 2]")
          .replace(std::string(kValid).find("l = 1.0"), 7, "design = \"manual\"\nkp = -2.0\nkq = -1.0"),
      "spec.toml");
  EXPECT_TRUE(manual.warnings.empty());
  EXPECT_TRUE(parse_sweep_spec(kValid, "spec.toml").warnings.empty());
}

// A method that reads none of an axis computes one run per value of it: said when that
// repeats many points (here none at 50 kp values: 1470 of its 1500 points), not for a few.
TEST(SweepSpec, AnAxisAMethodDoesNotReadIsWarnedAboutWhenItRepeatsManyPoints) {
  const SweepSpec spec = parse_sweep_spec(R"([sweep]
name = "repeats"
scenario = "didf_ex1"
methods = ["none", "didf"]
[fixed]
design = "manual"
kq = -1.0
[grid]
kp = { linspace = [-3.0, -1.0, 50] }
w_d = { linspace = [50.0, 150.0, 30] }
)",
                                          "spec.toml");
  ASSERT_EQ(spec.warnings.size(), 1u);
  EXPECT_EQ(spec.warnings[0],
            "spec.toml:9: grid.kp: method none does not read kp, so 1470 of its 1500 points repeat a run computed at "
            "another value; a sweep of its own without that axis would compute 30");
  // Three values of l repeat six points of `none`: no warning about it.
  const SweepSpec small = parse_sweep_spec(edited("w_d = { linspace = [50.0, 150.0, 3] }", "kp = [-2.0, -1.5, -1.0]")
                                               .replace(std::string(kValid).find("l = 1.0"), 7,
                                                        "design = \"manual\"\nkq = -1.0"),
                                           "spec.toml");
  EXPECT_TRUE(small.warnings.empty()) << small.warnings.front();
}

TEST(SweepSpec, NonAsciiTextInStringsAndCommentsIsFine) {
  EXPECT_EQ(error_of(edited("l = 1.0", "l = 1.0  # \xce\xb8 in rad, \"quoted\" 'too'")), "(no error)");
  EXPECT_EQ(error_of(edited("name = \"ex1\"", "name = \"ex1\"\ndescription = \"\xce\xb8 \\\" # \xc6\xb5\"")),
            "(no error)");
  EXPECT_EQ(error_of(edited("name = \"ex1\"", "name = \"ex1\"\ndescription = '''\n\xc6\xb5\n'''")), "(no error)");
}

// A spec must be a small regular file: a FIFO blocked, /dev/zero filled the memory, a
// directory read as an empty spec ("[sweep] table is missing").
TEST(SweepSpec, OnlySmallRegularFilesAreRead) {
  const auto dir = std::filesystem::temp_directory_path() / ("ctrlsweep_spec_files_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fifo = (dir / "fifo.toml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string big = (dir / "big.toml").string();
  std::ofstream(big) << kValid << "\n#" << std::string(kMaxSpecBytes, 'x') << "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dir.string(), "not a regular file (a directory)"},
      {fifo, "not a regular file (a device, FIFO or socket)"},
      {"/dev/zero", "not a regular file (a device, FIFO or socket)"},
      {(dir / "missing.toml").string(), "no such spec file"},
      {big, "larger than 1048576 bytes"},
  };
  for (const auto& [path, expected] : cases) {
    try {
      (void)load_sweep_spec(path);
      ADD_FAILURE() << path << " was read";
    } catch (const SpecError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(SweepSpec, TransientAndPendubotSpecsParse) {
  const SweepSpec t = parse_sweep_spec(R"(
[sweep]
name = "t"
scenario = "transient"
methods = ["scaled"]
[fixed]
base = "butterworth6"
scaling = "ratio"
[grid]
k = { logspace = [0.0, 0.5, 6] }
)", "t.toml");
  EXPECT_EQ(PointGrid(t).size(), 6);
  EXPECT_DOUBLE_EQ(PointGrid(t).point(5).values.number("k"), std::pow(10.0, 0.5));
  const std::string bad = error_of(R"(
[sweep]
name = "t"
scenario = "transient"
methods = ["scaled"]
[grid]
k = [1.0, 2.0]
)");
  EXPECT_NE(bad.find("spec.toml:5: sweep.methods: design = scaled"), std::string::npos) << bad;
  EXPECT_NE(bad.find("needs base or den"), std::string::npos) << bad;
}

TEST(SweepSpec, ZipAdvancesAxesTogetherAndKeepsFileOrder) {
  const SweepSpec spec = parse_sweep_spec(R"(
[sweep]
name = "z"
scenario = "didf_ex1"
methods = ["didf"]
[fixed]
design = "manual"
[grid]
w_d = [90.0, 110.0]
kp = [-2.0, -100.0]
kq = [-1.0, -3.0]
zip = [["kp", "kq"]]
)", "z.toml");
  const PointGrid grid(spec);
  ASSERT_EQ(grid.size(), 4);
  EXPECT_EQ(grid.point(0).params_json, R"({"method":"didf","w_d":90,"kp":-2,"kq":-1})");
  EXPECT_EQ(grid.point(1).params_json, R"({"method":"didf","w_d":90,"kp":-100,"kq":-3})");
  EXPECT_EQ(grid.point(2).params_json, R"({"method":"didf","w_d":110,"kp":-2,"kq":-1})");
}

TEST(SweepSpec, HashIgnoresFormattingButNotValues) {
  const SweepSpec a = parse_sweep_spec(kValid, "a.toml");
  const SweepSpec b = parse_sweep_spec(edited("l = 1.0", "l = 1   # same value, other spelling"), "b.toml");
  const SweepSpec c = parse_sweep_spec(edited("l = 1.0", "l = 2.0"), "c.toml");
  EXPECT_EQ(spec_hash(a), spec_hash(b));
  EXPECT_NE(spec_hash(a), spec_hash(c));
  // A fixed value equal to the default is the same grid as leaving it out.
  const SweepSpec d = parse_sweep_spec(edited("l = 1.0", ""), "d.toml");
  EXPECT_EQ(spec_hash(a), spec_hash(d));
  EXPECT_EQ(PointGrid(a).point(4).key, PointGrid(d).point(4).key);
  EXPECT_NE(PointGrid(a).point(4).key, PointGrid(c).point(4).key);
}

}  // namespace
}  // namespace ctrlsweep
