// `mpirun -np R ctrlsweep run` as a user runs it: one row per point with every metric
// bit for bit that of a one-thread plain run (disturbance methods of very different cost,
// and transient points), a worker SIGKILLed mid-run (nothing committed lost or doubled,
// the same command completes it), SIGINT and SIGUSR1 to mpirun, a rank that loaded
// another spec, and a build without the MPI plug-in launched under a launcher.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/sweeps/process_test_support.hpp"

namespace ctrlsweep {
namespace {

using testing_support::differences;
using testing_support::Output;
using testing_support::shell;
using testing_support::sqlite;
namespace fs = std::filesystem;

const std::string kBinary = CTRLSWEEP_BINARY;

// mpirun with what a 2-core test machine needs: more ranks than cores, and root in CI
// containers.
std::vector<std::string> mpirun_arguments(int ranks) {
  std::vector<std::string> args = {MPIEXEC_EXECUTABLE, "--oversubscribe", "-np", std::to_string(ranks)};
  if (geteuid() == 0) args.insert(args.begin() + 1, "--allow-run-as-root");
  return args;
}

std::string joined(const std::vector<std::string>& args) {
  std::string line;
  for (const std::string& a : args) line += (line.empty() ? "" : " ") + a;
  return line;
}

std::string mpirun(int ranks, const std::string& args) {
  return testing_support::mpi_sanitizer_environment() + joined(mpirun_arguments(ranks)) + " " + kBinary + " " + args;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t child = fork();
  if (child == 0) {
    if (const char* options = std::getenv("ASAN_OPTIONS")) {  // see mpi_sanitizer_environment()
      setenv("ASAN_OPTIONS", (std::string(options) + ":detect_leaks=0").c_str(), 1);
    }
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return child;
}

// The exit code of `child`, or -1 (after killing it) when it has not ended within
// `seconds`: a run that hangs fails the test instead of blocking it.
int wait_exit_code_within(pid_t child, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (waitpid(child, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int wait_exit_code(pid_t child) {
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The pid of rank `rank` of the ctrlsweep under mpirun whose command line names
// `database` (other tests may run theirs at the same time), found by its environment.
pid_t rank_pid(int rank, const std::string& database) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream exe_link(entry.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(exe_link)), {});
    if (cmdline.rfind(kBinary, 0) != 0 || cmdline.find(std::string(1, '\0') + database + '\0') == std::string::npos) {
      continue;
    }
    std::ifstream environ(entry.path() / "environ");
    std::string variable;
    while (std::getline(environ, variable, '\0')) {
      if (variable == wanted) return static_cast<pid_t>(std::stol(name));
    }
  }
  return -1;
}

// Whether process `pid` has its SIGUSR1 handler installed (bit 9 of SigCgt in
// /proc/PID/status): before that, a USR1 would end it.
bool catches_usr1(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGUSR1 - 1)) & 1;
  }
  return false;
}

class MpiRun : public testing_support::ScratchDirectoryTest {};

// Disturbance methods whose cost per point differs by ~10x, dithered DIDF among them.
const char* kDisturbanceSpec = R"([sweep]
name = "mpi-disturbance"
scenario = "didf_ex1"
methods = ["none", "didf", "didf_averaged", "afc_fixed", "adaptive_pll"]
[grid]
w_d = { linspace = [50.0, 150.0, 41] }
[traces]
keep = "first:60"
max_samples = 300
)";

// Transient points at ~20 us each: pieces of thousands.
const char* kTransientSpec = R"([sweep]
name = "mpi-transient"
scenario = "transient"
methods = ["scaled"]
[fixed]
base = "butterworth6"
scaling = "ratio"
[grid]
k = { linspace = [1.0, 3.0, 4000] }
)";

TEST_F(MpiRun, EveryPointOnceWithTheMetricsOfAOneThreadRun) {
  struct Case {
    const char* spec;
    const char* view;
  };
  for (const Case& c : {Case{kDisturbanceSpec, "v_disturbance"}, Case{kTransientSpec, "v_transient"}}) {
    const std::string spec = write("spec.toml", c.spec);
    const std::string reference = path(std::string(c.view) + "_ref.db");
    const Output plain = shell(kBinary + " run " + spec + " --db " + reference + " --threads 1 --quiet");
    ASSERT_EQ(plain.code, 0) << plain.text;
    EXPECT_EQ(sqlite(reference, "SELECT DISTINCT rank FROM v_points"), "0\n");
    for (int ranks : {2, 3}) {
      const std::string db = path(std::string(c.view) + "_np" + std::to_string(ranks) + ".db");
      const Output run = shell(mpirun(ranks, "run " + spec + " --db " + db + " --threads 1 --json --quiet"));
      ASSERT_EQ(run.code, 0) << run.text;
      EXPECT_NE(run.text.find("\"ranks\": " + std::to_string(ranks)), std::string::npos) << run.text;
      const std::string total = sqlite(reference, "SELECT count(*) FROM points");
      EXPECT_EQ(sqlite(db, "SELECT count(*), count(DISTINCT point_index) FROM points"),
                total.substr(0, total.size() - 1) + "|" + total);
      EXPECT_EQ(differences(db, reference, c.view), total.substr(0, total.size() - 1) + "|" +
                                                        total.substr(0, total.size() - 1) + "|0|0\n")
          << ranks << " ranks, " << c.view;
      // Traces too, sample for sample.
      EXPECT_EQ(sqlite(db, "ATTACH '" + reference + "' AS ref; SELECT count(*) FROM (SELECT point_index, signal, "
                           "sample, t, value FROM main.traces EXCEPT SELECT point_index, signal, sample, t, value "
                           "FROM ref.traces)"),
                "0\n");
      // Where each point was computed: ranks 0..R-1 on this host, and not all on rank 0.
      EXPECT_EQ(sqlite(db, "SELECT count(*) FROM v_points WHERE rank NOT BETWEEN 0 AND " + std::to_string(ranks - 1) +
                               " OR host IS NULL"),
                "0\n");
      EXPECT_NE(sqlite(db, "SELECT count(*) FROM v_points WHERE rank > 0"), "0\n");
      EXPECT_EQ(sqlite(db, "SELECT status, threads FROM sweeps"), "finished|" + std::to_string(ranks) + "\n");
    }
  }
}

// The long sweep the signal tests interrupt: ~4 s on two cores.
const char* kLongSpec = R"([sweep]
name = "mpi-long"
scenario = "didf_ex1"
methods = ["didf", "afc_fixed", "none"]
[grid]
w_d = { linspace = [60.0, 140.0, 2500] }
[solver]
integrator = "dopri5"  # integrated, not the exact paths: long enough to be signalled midway
)";

TEST_F(MpiRun, AWorkerKilledOrMpirunSignalledLosesNothingCommittedAndTheSameCommandCompletes) {
  const std::string spec = write("long.toml", kLongSpec);
  const std::string reference = path("reference.db");
  ASSERT_EQ(shell(kBinary + " run " + spec + " --db " + reference + " --quiet").code, 0);
  std::vector<std::string> command = mpirun_arguments(3);
  std::mt19937 random(std::random_device{}());
  const std::vector<std::string> run = {kBinary, "run", spec, "--db", "", "--threads", "1", "--quiet"};

  // SIGKILL to rank 1; SIGINT to mpirun (Open MPI stops the job: SIGTERM then, within
  // milliseconds, SIGKILL to every rank); SIGUSR1 to mpirun (forwarded to every rank: a
  // clean stop, exit 130).
  for (const int sig : {SIGKILL, SIGINT, SIGUSR1}) {
    const std::string db = path("run" + std::to_string(sig) + ".db");
    std::vector<std::string> args = command;
    args.insert(args.end(), run.begin(), run.end());
    args[args.size() - 4] = db;
    const pid_t launcher = spawn(args, path("mpirun.log"));
    // Once points are being stored, the worker dies at a random moment (0 to 1.5 s later,
    // of a ~4 s run); the moment is in every failure message.
    ASSERT_TRUE(testing_support::wait_until_points_stored(db, 60)) << read(path("mpirun.log"));
    const int delay_ms = sig == SIGKILL ? std::uniform_int_distribution(0, 1500)(random) : 500;
    SCOPED_TRACE("signal " + std::to_string(sig) + " after " + std::to_string(delay_ms) + " ms");
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    if (sig == SIGKILL) {
      const pid_t worker = rank_pid(1, db);
      ASSERT_GT(worker, 0);
      kill(worker, SIGKILL);
    } else {
      kill(launcher, sig);
    }
    const int code = wait_exit_code(launcher);
    const std::string log = read(path("mpirun.log"));
    EXPECT_NE(code, 0) << log;
    if (sig == SIGKILL) {
      EXPECT_NE(log.find("rank 1"), std::string::npos) << log;  // mpirun names the lost rank
    }
    if (sig == SIGUSR1) {
      EXPECT_EQ(code, 130) << log;
      EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "interrupted\n");
    }
    EXPECT_EQ(sqlite(db, "PRAGMA integrity_check"), "ok\n");
    const std::string stored = sqlite(db, "SELECT count(*) FROM points");
    EXPECT_EQ(sqlite(db, "SELECT count(*) || '|' || count(DISTINCT point_index) FROM points"),
              stored.substr(0, stored.size() - 1) + "|" + stored);
    EXPECT_LT(std::stol(stored), 7500) << "the run was stopped before its end";
    // What was committed is exactly what a plain run computes for those points.
    EXPECT_EQ(sqlite(db, "ATTACH '" + reference + "' AS ref; SELECT count(*) FROM (SELECT point_index, "
                         "residual_amplitude, ise, steps FROM main.v_disturbance EXCEPT SELECT point_index, "
                         "residual_amplitude, ise, steps FROM ref.v_disturbance)"),
              "0\n");
    // The same command completes it.
    const Output resumed = shell(testing_support::mpi_sanitizer_environment() + joined(args) + " --json");
    ASSERT_EQ(resumed.code, 0) << resumed.text;
    EXPECT_NE(resumed.text.find("\"already_stored\": " + stored.substr(0, stored.size() - 1)), std::string::npos)
        << resumed.text;
    EXPECT_EQ(differences(db, reference, "v_disturbance"), "7500|7500|0|0\n") << sig;
    EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "finished\n");
  }
}

// Stops that used to hang the end of MPI: USR1 while pieces of 10^4 transient points
// (larger than MPI's eager limit) are in flight, and USR1 to one worker alone, which
// stops with work in hand while the others go on. Both end (no hang: `timeout`), say
// what was not computed, and the same command completes the sweep.
TEST_F(MpiRun, StopsWithLargePiecesInFlightOrOfOneRankAloneEndInOrder) {
  std::string transient = kTransientSpec;
  transient.replace(transient.find("4000]"), 5, "300000]");
  const std::string spec = write("transient.toml", transient);
  const std::string db = path("transient.db");
  std::vector<std::string> args = mpirun_arguments(3);
  for (const std::string& a : {kBinary, std::string("run"), spec, std::string("--db"), db, std::string("--threads"),
                               std::string("1"), std::string("--quiet")}) {
    args.push_back(a);
  }
  {
    const pid_t launcher = spawn(args, path("usr1.log"));
    ASSERT_TRUE(testing_support::wait_until_points_stored(db, 60)) << read(path("usr1.log"));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(launcher, SIGUSR1);
    EXPECT_EQ(wait_exit_code_within(launcher, 120), 130) << read(path("usr1.log"));
    EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "interrupted\n");
  }
  {
    const std::string before = sqlite(db, "SELECT count(*) FROM points");
    const pid_t launcher = spawn(args, path("one.log"));
    // Rank 2 is running with its handlers, and the run stores points again: rank 2 then
    // holds pieces (two per rank while work remains).
    pid_t worker = -1;
    for (int i = 0; i < 1200 && (worker <= 0 || !catches_usr1(worker)); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      worker = rank_pid(2, db);
    }
    ASSERT_GT(worker, 0);
    ASSERT_TRUE(catches_usr1(worker));
    for (int i = 0; i < 1200 && sqlite(db, "SELECT count(*) FROM points") == before; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(worker, SIGUSR1);
    const int code = wait_exit_code_within(launcher, 120);
    const std::string log = read(path("one.log"));
    EXPECT_EQ(code, 130) << log;
    EXPECT_NE(log.find("rank(s) 2 stopped with work in hand"), std::string::npos) << log;
    EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "interrupted\n");
  }
  const Output resumed = shell(testing_support::mpi_sanitizer_environment() + joined(args));
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_EQ(sqlite(db, "SELECT count(*), count(DISTINCT point_index), min(status) FROM v_transient"),
            "300000|300000|ok\n");
  EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "finished\n");
}

TEST_F(MpiRun, ARankWithAnotherSpecStopsTheRunBeforeTheFileIsCreated) {
  const std::string a = write("a.toml", kDisturbanceSpec);
  std::string other = kDisturbanceSpec;
  other.replace(other.find("41]"), 3, "42]");
  const std::string b = write("b.toml", other);
  const std::string db = path("never.db");
  // MPMD: rank 0 runs a.toml, rank 1 b.toml.
  const std::vector<std::string> args = mpirun_arguments(1);
  const Output r = shell(testing_support::mpi_sanitizer_environment() + joined(args) + " " + kBinary + " run " + a +
                         " --db " + db + " : -np 1 " + kBinary + " run " + b + " --db " + db);
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("rank 1 on "), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("loaded another sweep spec than rank 0"), std::string::npos) << r.text;
  EXPECT_FALSE(fs::exists(db));
}

TEST_F(MpiRun, ABuildWithoutThePluginSaysSoUnderALauncherAndAPlainRunLoadsNoMpi) {
  // The program alone, without libctrlsweep_mpi.so beside it, as a build without MPI is.
  const std::string copy = path("ctrlsweep");
  fs::copy_file(kBinary, copy);
  fs::permissions(copy, fs::perms::owner_all);
  const std::string spec = write("spec.toml", kDisturbanceSpec);
  const Output r = shell("OMPI_COMM_WORLD_SIZE=2 OMPI_COMM_WORLD_RANK=0 " + copy + " run " + spec + " --db " +
                         path("x.db"));
  EXPECT_EQ(r.code, 2) << r.text;
  EXPECT_NE(r.text.find("ctrlsweep: error: started by an MPI launcher, but this ctrlsweep was built without MPI"),
            std::string::npos)
      << r.text;
  EXPECT_FALSE(fs::exists(path("x.db")));
  // A plain run links and loads no MPI library.
  EXPECT_EQ(shell("readelf -d " + kBinary + " | grep -c 'NEEDED.*mpi'").text, "0\n");
  // The dynamic loader's own record of every file it maps, dlopen included: a look at
  // /proc/PID/maps raced the run, which can finish in less time than any fixed delay.
  const Output plain = shell("(LD_DEBUG=files " + kBinary + " run " + spec + " --db " + path("plain.db") +
                             " --threads 1 --quiet 2>" + path("loader.log") + ")");
  EXPECT_EQ(plain.code, 0) << plain.text;
  const std::string loader = read(path("loader.log"));
  EXPECT_NE(loader.find("file=libc.so"), std::string::npos) << loader;
  EXPECT_EQ(loader.find("libmpi"), std::string::npos) << loader;
  EXPECT_EQ(loader.find("libctrlsweep_mpi"), std::string::npos) << loader;
}

}  // namespace
}  // namespace ctrlsweep
