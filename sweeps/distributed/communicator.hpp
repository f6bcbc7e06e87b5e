#pragma once
// Communicator: what an MPI run needs from MPI, as a small interface, so that the
// scheduling code (coordinator.hpp, worker.hpp) is plain C++ and a plain run never loads
// or starts MPI. The implementation over MPI (mpi_launch.hpp) lives in a plug-in loaded
// only when the process was started by an MPI launcher.
//
// Only the thread that created the communicator may call it (MPI_THREAD_FUNNELED).
// Sends never block: the bytes are handed to MPI at once (non-blocking send) and kept
// until delivered, so two ranks sending to each other at the same moment cannot
// deadlock, whatever the message sizes.

#include <cstddef>
#include <optional>
#include <vector>

#include "sweeps/distributed/messages.hpp"

namespace ctrlsweep::distributed {

struct Message {
  int source = -1;
  MessageTag tag = MessageTag::kHello;
  std::vector<std::byte> bytes;
};

class Communicator {
 public:
  Communicator() = default;
  Communicator(const Communicator&) = delete;
  Communicator& operator=(const Communicator&) = delete;
  virtual ~Communicator() = default;

  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void send(int destination, MessageTag tag, std::vector<std::byte> bytes) = 0;
  // The next waiting message from any rank, if one has arrived; never blocks.
  virtual std::optional<Message> poll() = 0;
  // Ends MPI in order: every rank calls it after its last message, and it returns when
  // all have (a barrier: rank 0 may still be committing). Waits up to 120 s for this
  // rank's sends and the others, and returns false without ending MPI if they do not
  // come (a rank gone). A rank that exits without
  // MPI_Finalize makes the launcher stop the whole job, which is what a rank failing
  // with an error wants.
  virtual bool finalize() = 0;
};

}  // namespace ctrlsweep::distributed
