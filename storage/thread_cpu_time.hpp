#pragma once
// CPU time of the calling thread, in seconds: what the writer, rank 0's coordinating
// thread and the storage benchmark report per point (wall time would count waiting for
// a core on a loaded machine).
#include <time.h>

namespace ctrlsweep {

inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace ctrlsweep
