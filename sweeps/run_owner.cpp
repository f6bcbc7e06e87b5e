#include "sweeps/run_owner.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

namespace ctrlsweep {

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

std::string displayed_status(const storage::SweepProgress& progress) {
  if (progress.status != "running" || progress.owner_pid <= 0 || progress.host != host_name()) return progress.status;
  if (progress.owner_pid > 0x7fffffff) return "stale";
  const bool exists = ::kill(static_cast<pid_t>(progress.owner_pid), 0) == 0 || errno == EPERM;
  return exists ? progress.status : "stale";
}

}  // namespace ctrlsweep
