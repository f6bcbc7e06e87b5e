#include "sweeps/sweep_runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <thread>
#include <ostream>

#include <fmt/format.h>

#include "storage/result_writer.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "sweeps/cost_estimate.hpp"
#include "sweeps/distributed/coordinator.hpp"
#include "sweeps/distributed/worker.hpp"
#include "sweeps/pending_points.hpp"
#include "sweeps/point_evaluation.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/point_reuse.hpp"
#include "sweeps/progress_reporter.hpp"
#include "sweeps/remaining_time.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep {
namespace {

using Clock = std::chrono::steady_clock;

// Points a run must have before its ETA starts from a sample of each method.
constexpr std::int64_t kSampledEtaPoints = 200;

}  // namespace

RunSummary run_sweep(const SweepSpec& spec, const std::string& database_path, const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count) {
    throw InputError(fmt::format("--shard {}/{}: expected i/N with 0 <= i < N", options.shard_index, options.shard_count));
  }
  const Clock::time_point started = Clock::now();
  const Scenario& scenario = *spec.scenario;
  const PointGrid grid(spec);
  RunSummary summary;
  summary.sweep = spec.name;
  summary.total_points = grid.size();
  const int local_threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  summary.threads = local_threads;
  distributed::Communicator* const communicator = options.communicator;
  summary.ranks = communicator != nullptr ? communicator->size() : 1;
  const auto signalled = [&] { return options.stop != nullptr && options.stop->load(std::memory_order_relaxed); };

  if (communicator != nullptr && communicator->rank() != 0) {
    summary.rank = communicator->rank();
    const distributed::WorkerSummary worker =
        distributed::run_worker(*communicator, spec, grid, local_threads, options.stop);
    if (worker.exit_code != 0 && worker.exit_code != 130) {
      throw std::runtime_error(fmt::format("rank {}: rank 0 stopped the run after an error", summary.rank));
    }
    summary.computed = worker.computed;
    summary.interrupted = worker.interrupted;
    summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return summary;
  }

  // Rank 0 (or the only process): every other rank says who it is before anything is
  // written, so that a rank with another spec stops the run with nothing changed.
  std::vector<distributed::RemoteRank> remote;
  std::vector<std::string> hosts{host_name()};
  if (communicator != nullptr && communicator->size() > 1) {
    const distributed::CoordinatorOptions defaults;
    std::optional<std::vector<distributed::RemoteRank>> hellos =
        distributed::gather_hellos(*communicator, spec, signalled, defaults.stop_grace_seconds);
    if (!hellos) {  // stopped before anything was opened: every rank was told to stop
      summary.interrupted = true;
      summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
      return summary;
    }
    remote = std::move(*hellos);
    for (const distributed::RemoteRank& r : remote) {
      hosts.push_back(r.host);
      summary.threads += r.threads;
    }
  }

  std::optional<storage::Database> db;
  std::int64_t sweep_id = 0;
  double elapsed_before = 0.0;
  if (!options.discard_results) {
    db.emplace(storage::open_results_database(database_path));
    sweep_id = storage::register_sweep(*db, sweep_definition(spec, grid.size()),
                                       {host_name(), summary.threads, static_cast<std::int64_t>(getpid())});
    elapsed_before = storage::sweep_elapsed_seconds(*db, sweep_id);
  }

  const std::int64_t shard_count = options.shard_count, shard = options.shard_index;
  const std::int64_t shard_slots = (grid.size() + shard_count - 1 - shard) / shard_count;
  summary.shard_points = shard_slots;
  if (db) {
    summary.already_stored = storage::count_stored_points(*db, sweep_id, shard, shard_count);
    summary.reused = reuse_stored_points(*db, sweep_id, spec, grid,
                                         {.shard = shard, .shard_count = shard_count, .threads = local_threads,
                                          .stop_requested = signalled});
    if (summary.reused > 0 && options.progress != nullptr) {
      *options.progress << fmt::format("ctrlsweep: {}: {} points reused from other sweeps of {} (same point key), "
                                       "not recomputed\n",
                                       spec.name, summary.reused, database_path)
                        << std::flush;
    }
  }
  // Which points are stored is read slab by slab, through a second connection (the
  // writer owns the first): memory for it does not grow with the grid.
  std::optional<storage::Database> reader;
  if (db) reader.emplace(storage::open_results_database_readonly(database_path));
  const std::int64_t to_do = summary.shard_points - summary.already_stored - summary.reused;
  PendingPoints pending(reader ? &*reader : nullptr,
                        {.sweep_id = sweep_id, .shard = shard, .shard_count = shard_count, .shard_slots = shard_slots,
                         .pending = to_do});

  std::atomic<std::int64_t> computed{0}, failed{0};
  std::unique_ptr<ProgressReporter> progress;
  std::unique_ptr<RemainingTime> remaining;
  if (options.progress != nullptr) {
    // The ETA weighs each method's points left by its cost: sampled up front when the
    // methods are several and the run long enough for the sample (a few points per
    // method, not stored) to cost little.
    const std::size_t methods = spec.methods.size();
    std::vector<std::int64_t> method_to_do(methods);
    for (std::size_t m = 0; m < methods; ++m) {
      const std::int64_t first = grid.first_of_method(m), last = first + grid.points_per_method() - 1;
      method_to_do[m] = shard_points_in(first, last, shard, shard_count) -
                        (reader ? storage::count_stored_points(*reader, sweep_id, shard, shard_count, first, last) : 0);
    }
    std::vector<double> sampled_cost;
    if (methods > 1 && to_do >= kSampledEtaPoints) {
      for (const MethodCost& c :
           estimate_cost(spec, grid, {.seconds_per_method = 0.02, .max_samples_per_method = 4, .measure_storage = false,
                                      .cancel = options.stop})
               .methods) {
        sampled_cost.push_back(c.seconds_per_point);
      }
    }
    remaining = std::make_unique<RemainingTime>(std::move(method_to_do), std::move(sampled_cost));
    progress = std::make_unique<ProgressReporter>(
        *options.progress, spec.name, to_do,
        ProgressOptions{.terminal = options.progress_terminal, .log_interval = options.log_interval,
                        .remaining = remaining.get()});
  }
  // Producers of the writer: rank 0's computing threads, and the coordinator's thread.
  const int coordinator_producer = local_threads;
  storage::ResultWriterOptions writer_options;
  writer_options.batch_rows = options.batch_rows;
  writer_options.batch_seconds = options.batch_seconds;
  writer_options.elapsed_before = elapsed_before;
  writer_options.producers = local_threads + 1;
  writer_options.rank_hosts = hosts;
  if (progress) writer_options.tick = [&] { progress->update(computed.load(), failed.load()); };
  std::optional<storage::ResultWriter> writer;
  if (db) writer.emplace(std::move(*db), sweep_id, scenario.family(), scenario.result_columns(), writer_options);
  // Each producer frees the points it made (returned by the writer once stored).
  const auto deliver = [&](std::vector<storage::StoredPoint>&& points, int producer) {
    for (const storage::StoredPoint& p : points) {
      if (p.outcome.status != "ok") failed.fetch_add(1, std::memory_order_relaxed);
      if (remaining) remaining->record(grid.method_of(p.index), p.wall_seconds);
    }
    computed.fetch_add(static_cast<std::int64_t>(points.size()), std::memory_order_relaxed);
    if (!writer) return;
    writer->push(std::move(points), producer);
    (void)writer->reclaim(producer);
  };

  std::atomic<bool> coordinator_failed{false};  // a failure of the coordinator or a thread stops the rest
  const auto stop_requested = [&] {
    return signalled() || (writer && writer->failed()) || coordinator_failed.load(std::memory_order_relaxed);
  };
  std::atomic<bool> cut_short{false};
  double evaluate_seconds = 0.0;
  constexpr std::size_t kHandOver = 64;  // points per push to the writer
  std::exception_ptr local_error;  // the first exception of rank 0's own threads
  const auto compute_locally = [&] {
#pragma omp parallel num_threads(local_threads) reduction(+ : evaluate_seconds)
    {
      try {
        const std::unique_ptr<ScenarioWorkspace> workspace = scenario.make_workspace();
        const int thread = omp_get_thread_num();
        std::vector<storage::StoredPoint> buffer;
        std::vector<std::int64_t> indices;
        Clock::time_point last_push = Clock::now();
        for (;;) {
          if (stop_requested()) {
            cut_short.store(true, std::memory_order_relaxed);
            break;
          }
          indices.clear();
          if (pending.take(2, indices) == 0) break;
          for (const std::int64_t index : indices) {
            storage::StoredPoint point = evaluate_grid_point(spec, grid, index, *workspace, options.stop);
            if (point.outcome.status == "interrupted") {
              cut_short.store(true, std::memory_order_relaxed);
              continue;
            }
            evaluate_seconds += point.wall_seconds;
            buffer.push_back(std::move(point));
          }
          if (buffer.size() >= kHandOver || Clock::now() - last_push > std::chrono::milliseconds(200)) {
            deliver(std::move(buffer), thread);
            buffer.clear();
            last_push = Clock::now();
          }
        }
        deliver(std::move(buffer), thread);
      } catch (...) {  // an exception may not leave the parallel region: stop the others, rethrow after
#pragma omp critical(ctrlsweep_runner_error)
        if (!local_error) local_error = std::current_exception();
        coordinator_failed.store(true);
      }
    }
  };

  if (remote.empty()) {
    compute_locally();
    if (local_error) std::rethrow_exception(local_error);
  } else {
    // Rank 0 computes on its own threads while this thread, the one MPI may be called
    // from, hands work to the other ranks and stores what they send.
    std::thread local(compute_locally);
    distributed::CoordinatorSummary coordinated;
    double remote_seconds = 0.0;  // this thread's own sum: the OpenMP reduction owns evaluate_seconds
    try {
      coordinated = distributed::coordinate(
          *communicator, grid, pending, remote,
          {.local_threads = local_threads, .result_columns = scenario.result_columns().size()},
          [&](std::vector<storage::StoredPoint>&& points) {
            for (const storage::StoredPoint& p : points) remote_seconds += p.wall_seconds;
            deliver(std::move(points), coordinator_producer);
          },
          stop_requested, [&] { return writer && writer->failed() ? 1 : 130; });
    } catch (...) {
      coordinator_failed.store(true);
      local.join();
      throw;
    }
    local.join();
    if (local_error) std::rethrow_exception(local_error);
    evaluate_seconds += remote_seconds;
    summary.received = coordinated.received;
    summary.coordinator_cpu_seconds = coordinated.cpu_seconds;
    summary.abandoned_ranks = coordinated.abandoned_ranks;
    summary.unresponsive_ranks = coordinated.unresponsive_ranks;
    if (!summary.abandoned_ranks.empty() || !summary.unresponsive_ranks.empty()) cut_short.store(true);
  }
  reader.reset();
  storage::ResultWriterSummary written;
  if (writer) {
    written = writer->close();
  } else {
    written.inserted = computed.load();
  }
  if (progress) progress->finish(computed.load(), failed.load());

  summary.computed = written.inserted;
  summary.skipped_present = written.already_stored;
  summary.failed = failed.load();
  summary.interrupted = cut_short.load() || signalled();
  summary.storage_seconds = written.storage_seconds;
  summary.storage_cpu_seconds = written.storage_cpu_seconds;
  summary.evaluate_seconds = evaluate_seconds;
  summary.transactions = written.transactions;
  summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();

  if (!options.discard_results) {
    storage::Database end_db = storage::open_results_database(database_path);
    storage::end_sweep_run(end_db, sweep_id, elapsed_before + summary.wall_seconds,
                           summary.interrupted ? "interrupted" : "incomplete");
  }
  return summary;
}

}  // namespace ctrlsweep
