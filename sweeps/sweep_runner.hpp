#pragma once
// run_sweep(): expands a validated spec into points, skips those the database already
// holds (so the same command resumes an interrupted sweep), copies those another sweep
// of the file stored under the same point key (so an extended grid under a new name
// computes only its new points), evaluates the rest on
// OpenMP threads (dynamic scheduling, one scenario workspace per thread) and hands the
// results to the single ResultWriter. Per-point failures are stored with their status
// and reason and the sweep goes on; a point whose evaluation was cut short by a stop
// request is not stored (it stays pending and runs again on resume).
//
// Results do not depend on the thread or rank count: each point is a pure function of
// its parameters (Scenario contract), and only the order of insertion varies.
//
// Under MPI (RunOptions::communicator), rank 0 runs as above and also hands pieces of
// the pending points to the other ranks, storing what they send back; on the other
// ranks run_sweep() evaluates what rank 0 sends, opens no file and returns a summary
// with `computed` only. A point is stored once whichever rank computed it.

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>

#include <vector>

#include "sweeps/distributed/communicator.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep {

struct RunOptions {
  int threads = 0;          // 0: OpenMP's default (OMP_NUM_THREADS or the core count)
  int shard_index = 0;      // this process computes the points with index % shard_count == shard_index
  int shard_count = 1;
  std::ostream* progress = nullptr;  // progress bar / log lines; nullptr: silent
  bool progress_terminal = false;
  double log_interval = 10.0;
  const std::atomic<bool>* stop = nullptr;  // set by a signal: finish in-flight points, commit, return
  int batch_rows = 4096;
  double batch_seconds = 0.5;
  // Benchmarks only: evaluate every point and store nothing (no file is opened), to
  // measure what storage adds to a sweep's wall time.
  bool discard_results = false;
  // An MPI run (null: a plain run). Rank 0 stores and schedules, also computing on its
  // `threads`; every other rank only computes (see distributed/coordinator.hpp).
  distributed::Communicator* communicator = nullptr;
};

struct RunSummary {
  std::string sweep;
  std::int64_t total_points = 0;     // in the whole grid
  std::int64_t shard_points = 0;     // in this shard
  std::int64_t already_stored = 0;   // of this shard, before the run
  std::int64_t reused = 0;           // copied from other sweeps of the file (point_reuse.hpp)
  std::int64_t computed = 0;         // evaluated and stored by this run
  std::int64_t failed = 0;           // of those, with a status other than ok
  std::int64_t skipped_present = 0;  // computed but already stored by another process
  bool interrupted = false;
  int threads = 1;                   // computing threads, over every rank
  double wall_seconds = 0.0;
  double storage_seconds = 0.0;      // the writer thread's wall time inside SQLite
  double storage_cpu_seconds = 0.0;  // the writer thread's CPU time (all of it is storage)
  double evaluate_seconds = 0.0;     // sum over points of their evaluation time
  std::int64_t transactions = 0;
  int rank = 0;                      // this process's MPI rank (0 without MPI)
  int ranks = 1;                     // processes in the run
  // MPI rank 0: ranks that stopped by themselves with work in hand (their points were
  // not computed), and ranks that did not answer a stop in time (MPI cannot then be
  // ended in order: the process exits without it).
  std::vector<int> abandoned_ranks, unresponsive_ranks;
  std::int64_t received = 0;         // MPI rank 0: points computed by the other ranks
  double coordinator_cpu_seconds = 0.0;  // MPI rank 0: CPU time receiving and scheduling them
};

// Throws InputError for a database that cannot hold this sweep (another grid under the
// same name, a newer schema) before writing anything; StorageError for I/O failures.
RunSummary run_sweep(const SweepSpec& spec, const std::string& database_path, const RunOptions& options);

}  // namespace ctrlsweep
