#include "sweeps/distributed/worker.hpp"

#include <omp.h>

#include <chrono>
#include <deque>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "engine/engine_version.hpp"
#include "sweeps/point_evaluation.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep::distributed {

WorkerSummary run_worker(Communicator& communicator, const SweepSpec& spec, const PointGrid& grid, int threads,
                         const std::atomic<bool>* stop) {
  const auto stopped = [&] { return stop != nullptr && stop->load(std::memory_order_relaxed); };
  communicator.send(0, MessageTag::kHello,
                    encode(Hello{host_name(), threads, spec_hash(spec), std::string(kEngineVersion)}));
  std::vector<std::unique_ptr<ScenarioWorkspace>> workspaces(static_cast<std::size_t>(threads));
  std::deque<Work> queue;
  WorkerSummary summary;
  bool coordinator_stopped = false, final_sent = false;
  for (;;) {
    // Everything that has arrived; wait (without spinning on a core the computing
    // threads of this node need) only when nothing is left to do.
    while (auto message = communicator.poll()) {
      if (message->source != 0) throw MessageError(fmt::format("message from rank {}, not the coordinator", message->source));
      if (message->tag == MessageTag::kWork) {
        queue.push_back(decode_work(message->bytes));
      } else if (message->tag == MessageTag::kStop) {
        summary.exit_code = decode_stop(message->bytes).exit_code;
        coordinator_stopped = true;
      } else {
        throw MessageError(fmt::format("unexpected message (tag {}) from the coordinator", static_cast<int>(message->tag)));
      }
    }
    if (coordinator_stopped || stopped()) break;
    if (queue.empty()) {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
      continue;
    }
    const Work work = std::move(queue.front());
    queue.pop_front();
    const std::size_t n = work.indices.size();
    std::vector<storage::StoredPoint> points(n);
    std::vector<char> completed(n, 0);
#pragma omp parallel num_threads(threads)
    {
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
    }
    Results results;
    results.final = stopped();
    for (std::size_t i = 0; i < n; ++i) {
      if (completed[i]) results.points.push_back(std::move(points[i]));
    }
    summary.computed += static_cast<std::int64_t>(results.points.size());
    communicator.send(0, MessageTag::kResults, encode(results));
    final_sent = results.final;
    if (final_sent) break;
  }
  // The coordinator waits for every rank's final message before it ends the run.
  if (!final_sent) communicator.send(0, MessageTag::kResults, encode(Results{true, {}}));
  summary.interrupted = stopped() || summary.exit_code == 130;
  return summary;
}

}  // namespace ctrlsweep::distributed
