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
#include <optional>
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

// Waits for every other rank's Hello. Throws InputError when a rank loaded another sweep
// or runs another engine version. When a stop comes first, every rank is told to stop
// (exit 130), their final messages are awaited up to `grace_seconds`, and the result
// is empty.
std::optional<std::vector<RemoteRank>> gather_hellos(Communicator& communicator, const SweepSpec& spec,
                                                     const std::function<bool()>& stop_requested,
                                                     double grace_seconds);

struct CoordinatorOptions {
  double piece_seconds = 0.5;         // target evaluation time of one piece on one rank
  std::int64_t max_piece_points = 16384;
  int local_threads = 0;              // rank 0's own computing threads (for the balance cap)
  std::size_t result_columns = 0;     // cells every received point must have
  // How long a stop waits for the workers' last results (a worker sees the stop between
  // two pieces, which take about piece_seconds).
  double stop_grace_seconds = 10.0;
};

struct CoordinatorSummary {
  std::int64_t received = 0;          // points received from workers
  double cpu_seconds = 0.0;           // this thread's CPU time: receiving, decoding, scheduling
  // Ranks that stopped (a signal to them alone) while holding work: their points were not
  // computed, so the run is incomplete, but they ended in order.
  std::vector<int> abandoned_ranks;
  // Ranks whose final message did not come within the grace time of a stop: MPI cannot
  // be ended in order with them, the process must exit without it.
  std::vector<int> unresponsive_ranks;
};

// Hands the pending points to the remote ranks and passes each received batch to
// `deliver` (rank set, ready to store) until no work is left and every rank has sent its
// final message, or until `stop_requested()`: then every rank is told to stop with
// `stop_exit_code()` and its last results are awaited up to the grace time. Every rank
// gets exactly one Stop, which also answers its final message. A received point must
// belong to the piece the rank was answering (MessageError otherwise).
CoordinatorSummary coordinate(Communicator& communicator, const PointGrid& grid, PendingPoints& pending,
                              const std::vector<RemoteRank>& remote, const CoordinatorOptions& options,
                              const std::function<void(std::vector<storage::StoredPoint>&&)>& deliver,
                              const std::function<bool()>& stop_requested, const std::function<int()>& stop_exit_code);

}  // namespace ctrlsweep::distributed
