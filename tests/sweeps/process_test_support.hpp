#pragma once
// For the tests that run ctrlsweep (or mpirun) as a process: a shell with its output and
// exit code, and a fixture owning a scratch directory named after the test.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace ctrlsweep::testing_support {

struct Output {
  int code;
  std::string text;
};

// Runs a shell command, capturing stdout and stderr together.
inline Output shell(const std::string& command) {
  std::string text;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), text};
}

// What the stock sqlite3 shell prints for `sql` on `db` (a line per row, '|' between columns).
inline std::string sqlite(const std::string& db, const std::string& sql) {
  return shell("sqlite3 -batch " + db + " \"" + sql + "\"").text;
}

// Waits until the results file exists and holds at least one point (the run is under
// way: its signal handlers are installed), up to `seconds`; false if it never does.
// Reads without creating the file (a read-only URI).
inline bool wait_until_points_stored(const std::string& db, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(db)) {
      const Output count = shell("sqlite3 -batch 'file:" + db + "?mode=ro' 'SELECT count(*) > 0 FROM points'");
      if (count.code == 0 && count.text == "1\n") return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// "rows in db|rows in reference|rows of db not in reference|rows of reference not in db"
// for `view`, comparing every column but the timing one (wall_seconds) by value: REAL
// columns compare bit for bit.
inline std::string differences(const std::string& db, const std::string& reference, const std::string& view) {
  std::string columns = sqlite(reference, "SELECT group_concat(quote(name), ',') FROM pragma_table_info('" + view +
                                              "') WHERE name <> 'wall_seconds'");
  columns.erase(columns.find_last_not_of('\n') + 1);
  const auto minus = [&](const std::string& a, const std::string& b) {
    return "(SELECT count(*) FROM (SELECT " + columns + " FROM " + a + "." + view + " EXCEPT SELECT " + columns +
           " FROM " + b + "." + view + "))";
  };
  return sqlite(db, "ATTACH '" + reference + "' AS ref; SELECT (SELECT count(*) FROM main." + view +
                        "), (SELECT count(*) FROM ref." + view + "), " + minus("main", "ref") + ", " +
                        minus("ref", "main") + ";");
}

// For commands that start MPI ranks: in the sanitizer build, the ranks run without
// LeakSanitizer. Open MPI never frees what its initialisation allocates (open-mpi/ompi
// issues 6242 and 12584), and it unloads the components that allocated it at finalize,
// so the reports cannot even be attributed. AddressSanitizer's other checks and
// UndefinedBehaviorSanitizer stay on; ctrlsweep's own code in the ranks is leak-checked
// by the plain runs and unit tests of the same functions.
inline std::string mpi_sanitizer_environment() {
  const char* options = std::getenv("ASAN_OPTIONS");
  if (options == nullptr) return "";
  return std::string("ASAN_OPTIONS='") + options + ":detect_leaks=0' ";
}

class ScratchDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("ctrlsweep_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  static std::string read(const std::string& file) {
    std::ifstream f(file, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
  }
  std::filesystem::path dir_;
};

}  // namespace ctrlsweep::testing_support
