#pragma once
// The messages between the ranks of an MPI run (see coordinator.hpp for the protocol),
// as bytes. Every rank runs the same ctrlsweep build on the same architecture (a
// header with a format version and the sizes of the encoded types is checked), so
// numbers travel as their native bytes: metrics arrive bit for bit as computed.
// Decoding checks every length against the message and throws MessageError: a message
// is never read past its end.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "storage/result_writer.hpp"

namespace ctrlsweep::distributed {

enum class MessageTag : int {
  kHello = 1,    // worker -> coordinator, once: who it is and which sweep it loaded
  kWork = 2,     // coordinator -> worker: point indices to evaluate
  kResults = 3,  // worker -> coordinator: evaluated points of one piece of work
  kStop = 4,     // coordinator -> worker: no more work; exit with the code given
};

struct MessageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Hello {
  std::string host;
  int threads = 1;
  std::string spec_hash;       // the sweep the worker loaded: must be the coordinator's
  std::string engine_version;  // and so must the engine that evaluates it
};

struct Work {
  std::vector<std::int64_t> indices;
};

struct Results {
  bool final = false;  // the worker's last message: it stops after sending it
  std::vector<storage::StoredPoint> points;
};

struct Stop {
  int exit_code = 0;
};

std::vector<std::byte> encode(const Hello& message);
std::vector<std::byte> encode(const Work& message);
std::vector<std::byte> encode(const Results& message);
std::vector<std::byte> encode(const Stop& message);

Hello decode_hello(std::span<const std::byte> bytes);
Work decode_work(std::span<const std::byte> bytes);
Results decode_results(std::span<const std::byte> bytes);
Stop decode_stop(std::span<const std::byte> bytes);

}  // namespace ctrlsweep::distributed
