#pragma once
// run_worker(): what every rank but 0 does in an MPI run. It introduces itself to the
// coordinator (rank 0) with the sweep it loaded, then evaluates the pieces of work it is
// sent, on `threads` OpenMP threads, and sends each piece's points back, until the
// coordinator says stop or a signal arrives. It opens no file: rank 0 alone stores.
//
// On a stop signal it finishes no further point, sends the points it completed (the
// coordinator stores them) with its final message and returns interrupted; points cut
// short are not sent and run again on resume. It returns only after the coordinator's
// Stop, which answers every final message.

#include <atomic>
#include <cstdint>

#include "sweeps/distributed/communicator.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep::distributed {

struct WorkerSummary {
  std::int64_t computed = 0;  // points evaluated and sent
  bool interrupted = false;   // stopped by a signal or by the coordinator's interruption
  int exit_code = 0;          // what the coordinator asked this rank to exit with
};

WorkerSummary run_worker(Communicator& communicator, const SweepSpec& spec, const PointGrid& grid, int threads,
                         const std::atomic<bool>* stop);

}  // namespace ctrlsweep::distributed
