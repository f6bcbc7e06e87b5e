#pragma once
// The process that runs a sweep, as a results file records it (host and process id while
// the sweep's status is `running`), and whether that process is still there: a sweep
// whose run was killed (SIGKILL, a lost node) keeps the status `running`, and `status`
// shows it as `stale` when its process is known to be gone.

#include <string>

#include "storage/sweep_store.hpp"

namespace ctrlsweep {

// This machine's host name ("unknown" when it cannot be read).
std::string host_name();

// The status to show: `stale` for a running sweep whose process, on this host, no longer
// exists; otherwise the stored status (a run on another host cannot be checked).
std::string displayed_status(const storage::SweepProgress& progress);

}  // namespace ctrlsweep
