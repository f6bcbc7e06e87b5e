#pragma once
// The coordinator of an MPI run: rank 0, which owns the results file (the single
// writer) and the schedule. Protocol:
//   worker -> 0  Hello    once, at start: host, threads, the sweep and engine it loaded
//   0 -> worker  Work     point indices to evaluate (up to two pieces outstanding per
//                         rank, so a worker never waits for its next piece)
//   worker -> 0  Results  the evaluated points of one piece (the last one says final)
//   0 -> worker  Stop     no more work, with the exit code the worker should return
// Pieces are sized from the measured cost per point of each method (about half a second
// of the worker's threads, capped so that the last pieces still balance), so cheap
// transient points travel in thousands and expensive disturbance runs in a few.
//
// Only the thread that created the Communicator calls these functions.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sweeps/distributed/communicator.hpp"
#include "sweeps/pending_points.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep::distributed {

struct RemoteRank {
  int rank = 0;
  std::string host;
  int threads = 1;
};

// Waits for every other rank's Hello (stop-aware: empty when a stop came first). Throws
// InputError when a rank loaded another sweep or runs another engine version.
std::vector<RemoteRank> gather_hellos(Communicator& communicator, const SweepSpec& spec,
                                      const std::function<bool()>& stop_requested);

struct CoordinatorOptions {
  double piece_seconds = 0.5;         // target evaluation time of one piece on one rank
  std::int64_t max_piece_points = 16384;
  int local_threads = 0;              // rank 0's own computing threads (for the balance cap)
  // How long a stop waits for the workers' last results: below the second Open MPI's
  // mpirun gives its ranks between SIGTERM and SIGKILL (odls_base_sigkill_timeout).
  double stop_grace_seconds = 0.5;
};

struct CoordinatorSummary {
  std::int64_t received = 0;          // points received from workers
  double cpu_seconds = 0.0;           // this thread's CPU time: receiving, decoding, scheduling
  std::vector<int> lost_ranks;        // ranks whose final message never came (stop only)
};

// Hands the pending points to the remote ranks and passes each received batch to
// `deliver` (rank set, ready to store) until no work is left and every rank has sent its
// final message, or until `stop_requested()`: then every rank is told to stop with
// `stop_exit_code()` and its last results are awaited up to the grace time.
CoordinatorSummary coordinate(Communicator& communicator, const PointGrid& grid, PendingPoints& pending,
                              const std::vector<RemoteRank>& remote, const CoordinatorOptions& options,
                              const std::function<void(std::vector<storage::StoredPoint>&&)>& deliver,
                              const std::function<bool()>& stop_requested, const std::function<int()>& stop_exit_code);

}  // namespace ctrlsweep::distributed
