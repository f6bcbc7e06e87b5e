// The Slurm recipes of sweeps/cluster, run the way Slurm runs them (bash, with the
// SLURM_* variables Slurm sets) but without a Slurm controller: the array route (three
// shard tasks, then the merge) and the MPI route (two ranks) give the results of a
// plain run, and USR1 to the MPI batch script (what --signal=B:USR1 sends before the
// time limit) stops the job cleanly with exit 130, after which the same job completes.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "tests/sweeps/process_test_support.hpp"

namespace ctrlsweep {
namespace {

using testing_support::differences;
using testing_support::Output;
using testing_support::shell;
using testing_support::sqlite;

const std::string kBinary = CTRLSWEEP_BINARY;
const std::string kRecipes = std::string(CTRLSWEEP_SOURCE_DIR) + "/sweeps/cluster/";

const char* kSpec = R"([sweep]
name = "cluster-recipes"
scenario = "didf_ex1"
methods = ["didf", "afc_fixed", "none"]
[grid]
w_d = { linspace = [60.0, 140.0, 2000] }
[solver]
integrator = "dopri5"  # integrated, not the exact paths: long enough to be signalled midway
)";

std::string mpirun_environment() {
  return std::string("MPIRUN=") + MPIEXEC_EXECUTABLE + " MPIRUN_ARGS='--oversubscribe" +
         (geteuid() == 0 ? " --allow-run-as-root'" : "'");
}

using SlurmRecipes = testing_support::ScratchDirectoryTest;

TEST_F(SlurmRecipes, ArrayTasksThenMergeGiveThePlainRunsResults) {
  const std::string spec = write("spec.toml", kSpec);
  const std::string reference = path("reference.db");
  ASSERT_EQ(shell(kBinary + " run " + spec + " --db " + reference + " --quiet").code, 0);
  for (int task = 0; task < 3; ++task) {
    const Output r = shell("CTRLSWEEP=" + kBinary + " SLURM_ARRAY_TASK_ID=" + std::to_string(task) +
                           " SLURM_CPUS_PER_TASK=1 bash " + kRecipes + "slurm_shards.sbatch " + spec + " " +
                           path("shards") + " 3");
    ASSERT_EQ(r.code, 0) << r.text;
  }
  const Output merge = shell("CTRLSWEEP=" + kBinary + " bash " + kRecipes + "slurm_merge.sbatch " + path("shards") +
                             " " + path("merged.db"));
  ASSERT_EQ(merge.code, 0) << merge.text;
  EXPECT_EQ(differences(path("merged.db"), reference, "v_disturbance"), "6000|6000|0|0\n");
  EXPECT_EQ(shell("bash " + kRecipes + "slurm_merge.sbatch " + path("empty") + " " + path("m.db")).code, 2);
  EXPECT_NE(shell("bash " + kRecipes + "slurm_shards.sbatch " + spec + " " + path("x") + " 3").text.find(
                "not a Slurm array task"),
            std::string::npos);
}

TEST_F(SlurmRecipes, MpiJobGivesThePlainRunsResultsAndStopsCleanlyOnUsr1) {
  const std::string spec = write("spec.toml", kSpec);
  const std::string reference = path("reference.db"), db = path("mpi.db");
  ASSERT_EQ(shell(kBinary + " run " + spec + " --db " + reference + " --quiet").code, 0);
  const std::string job = testing_support::mpi_sanitizer_environment() + "CTRLSWEEP=" + kBinary + " SLURM_NTASKS=2 SLURM_CPUS_PER_TASK=1 " + mpirun_environment() +
                          " bash " + kRecipes + "slurm_mpi.sbatch " + spec + " " + db;
  // USR1 to the batch script, as Slurm's --signal=B:USR1 sends it, half a second after
  // the first points are stored (the ranks' handlers are installed by then).
  const std::string started = "[ -f " + db + " ] && [ \"$(sqlite3 -batch 'file:" + db +
                              "?mode=ro' 'SELECT count(*) > 0 FROM points' 2>/dev/null)\" = 1 ]";
  const Output stopped = shell(job + " & job=$!; for i in $(seq 600); do " + started +
                               " && break; sleep 0.1; done; sleep 0.5; kill -USR1 $job; wait $job; echo \"exit $?\"");
  EXPECT_NE(stopped.text.find("exit 130"), std::string::npos) << stopped.text;
  EXPECT_EQ(sqlite(db, "SELECT status FROM sweeps"), "interrupted\n") << stopped.text;
  const Output completed = shell(job);
  ASSERT_EQ(completed.code, 0) << completed.text;
  EXPECT_EQ(differences(db, reference, "v_disturbance"), "6000|6000|0|0\n");
  EXPECT_EQ(sqlite(db, "SELECT count(DISTINCT rank) FROM v_points WHERE rank IS NOT NULL"), "2\n");
}

}  // namespace
}  // namespace ctrlsweep
