#pragma once
// StopSignal: while alive, SIGINT, SIGTERM and SIGUSR1 set a flag instead of killing the
// process, so a sweep can finish its in-flight points, commit and exit 130. SIGUSR1 is
// the one an MPI launcher forwards to every rank (Open MPI's mpirun does) and the one a
// batch system sends before a job's time limit when asked (Slurm: --signal=USR1@120). The same signal a
// second time restores its default action and re-raises it (a user pressing Ctrl-C
// twice means it); a different one is part of the same stop (Slurm sends TERM to every
// process after the USR1 a batch script forwarded).
// A signal handler can only reach process-wide state: the flag is the one global of the
// program, owned by this class; at most one StopSignal may exist at a time.

#include <atomic>

namespace ctrlsweep {

class StopSignal {
 public:
  StopSignal();
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  const std::atomic<bool>& flag() const;
  bool requested() const { return flag().load(std::memory_order_relaxed); }
  int signal_number() const;  // the signal received (0 if none)
};

}  // namespace ctrlsweep
