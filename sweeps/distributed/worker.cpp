#include "sweeps/distributed/worker.hpp"

#include <omp.h>

#include <chrono>
#include <deque>
#include <exception>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "engine/scenario/engine_version.hpp"
#include "sweeps/point_evaluation.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep::distributed {
namespace {

void idle() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }

}  // namespace

WorkerSummary run_worker(Communicator& communicator, const SweepSpec& spec, const PointGrid& grid, int threads,
                         const std::atomic<bool>* stop) {
  const auto stopped = [&] { return stop != nullptr && stop->load(std::memory_order_relaxed); };
  communicator.send(0, MessageTag::kHello,
                    encode(Hello{host_name(), threads, spec_hash(spec), std::string(kEngineVersion)}));
  std::vector<std::unique_ptr<ScenarioWorkspace>> workspaces(static_cast<std::size_t>(threads));
  std::deque<Work> queue;
  WorkerSummary summary;
  bool stop_received = false;
  // Everything that has arrived from the coordinator.
  const auto receive_all = [&] {
    while (auto message = communicator.poll()) {
      if (message->source != 0) throw MessageError(fmt::format("message from rank {}, not the coordinator", message->source));
      if (message->tag == MessageTag::kWork) {
        queue.push_back(decode_work(message->bytes));
      } else if (message->tag == MessageTag::kStop) {
        summary.exit_code = decode_stop(message->bytes).exit_code;
        stop_received = true;
      } else {
        throw MessageError(fmt::format("unexpected message (tag {}) from the coordinator", static_cast<int>(message->tag)));
      }
    }
  };
  bool final_sent = false;
  while (!final_sent) {
    receive_all();
    if (stop_received || stopped()) break;
    if (queue.empty()) {  // wait without spinning on a core this node's threads need
      idle();
      continue;
    }
    const Work work = std::move(queue.front());
    queue.pop_front();
    const std::size_t n = work.indices.size();
    std::vector<storage::StoredPoint> points(n);
    std::vector<char> completed(n, 0);
    std::exception_ptr error;
#pragma omp parallel num_threads(threads)
    {
      try {
        auto& workspace = workspaces[static_cast<std::size_t>(omp_get_thread_num())];
        if (!workspace) workspace = spec.scenario->make_workspace();
#pragma omp for schedule(dynamic, 1)
        for (std::size_t i = 0; i < n; ++i) {
          if (stopped()) continue;
          storage::StoredPoint point = evaluate_grid_point(spec, grid, work.indices[i], *workspace, stop);
          if (point.outcome.status == "interrupted") continue;
          points[i] = std::move(point);
          completed[i] = 1;
        }
      } catch (...) {  // an exception may not leave the parallel region
#pragma omp critical(ctrlsweep_worker_error)
        if (!error) error = std::current_exception();
      }
    }
    if (error) std::rethrow_exception(error);
    Results results;
    results.final = stopped();
    for (std::size_t i = 0; i < n; ++i) {
      if (completed[i]) results.points.push_back(std::move(points[i]));
    }
    summary.computed += static_cast<std::int64_t>(results.points.size());
    communicator.send(0, MessageTag::kResults, encode(results));
    final_sent = results.final;
  }
  // The coordinator stores nothing from this rank after its final message, and answers
  // it with Stop if it has not sent one: every piece it sent before (MPI keeps the order
  // of one sender's messages) is received, and discarded, on the way, so that no send
  // of either side is left waiting for its receiver at MPI_Finalize.
  if (!final_sent) communicator.send(0, MessageTag::kResults, encode(Results{true, {}}));
  while (!stop_received) {
    receive_all();
    if (!stop_received) idle();
  }
  summary.interrupted = stopped() || summary.exit_code == 130;
  return summary;
}

}  // namespace ctrlsweep::distributed
