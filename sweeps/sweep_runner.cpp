#include "sweeps/sweep_runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <ostream>

#include <fmt/format.h>

#include "engine/engine_version.hpp"
#include "storage/result_writer.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/progress_reporter.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep {
namespace {

using Clock = std::chrono::steady_clock;

// Evaluates one point; every failure becomes a recorded status.
storage::StoredPoint evaluate_point(const Scenario& scenario, const GridPoint& point, ScenarioWorkspace& workspace,
                                    const EvaluateOptions& options) {
  storage::StoredPoint stored;
  stored.index = point.index;
  stored.key = point.key;
  stored.method = point.method;
  stored.params_json = point.params_json;
  const Clock::time_point t0 = Clock::now();
  const auto failure = [&](std::string status, std::string message) {
    stored.outcome = PointOutcome{};
    stored.outcome.status = std::move(status);
    stored.outcome.message = std::move(message);
    stored.outcome.cells.assign(scenario.result_columns().size(), std::monostate{});
  };
  try {
    stored.outcome = scenario.evaluate(point.values, workspace, options);
  } catch (const InputError& e) {
    failure("invalid", e.what());
  } catch (const std::exception& e) {
    failure("error", e.what());
  }
  stored.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return stored;
}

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
  summary.threads = options.threads > 0 ? options.threads : omp_get_max_threads();

  std::optional<storage::Database> db;
  std::int64_t sweep_id = 0;
  double elapsed_before = 0.0;
  if (!options.discard_results) {
    db.emplace(storage::open_results_database(database_path));
    storage::SweepDefinition definition;
    definition.name = spec.name;
    definition.scenario = std::string(scenario.name());
    definition.family = std::string(to_string(scenario.family()));
    definition.description = spec.description;
    definition.spec_path = spec.path;
    definition.spec_text = spec.text;
    definition.spec_hash = spec_hash(spec);
    definition.base_params = base_params_json(spec);
    definition.grid = grid_json(spec);
    definition.engine_version = std::string(kEngineVersion);
    definition.total_points = grid.size();
    sweep_id = storage::register_sweep(*db, definition, {host_name(), summary.threads, static_cast<std::int64_t>(getpid())});
    elapsed_before = storage::sweep_elapsed_seconds(*db, sweep_id);
  }

  const std::int64_t shard_count = options.shard_count, shard = options.shard_index;
  const std::int64_t shard_slots = (grid.size() + shard_count - 1 - shard) / shard_count;
  summary.shard_points = shard_slots;
  if (db) summary.already_stored = storage::count_stored_points(*db, sweep_id, shard, shard_count);
  // Which points are stored is read chunk by chunk, through a second connection (the
  // writer owns the first): memory for it does not grow with the grid.
  std::optional<storage::Database> reader;
  if (db) reader.emplace(storage::open_results_database_readonly(database_path));
  const std::int64_t to_do = summary.shard_points - summary.already_stored;

  std::atomic<std::int64_t> computed{0}, failed{0};
  std::unique_ptr<ProgressReporter> progress;
  if (options.progress != nullptr) {
    progress = std::make_unique<ProgressReporter>(
        *options.progress, spec.name, to_do,
        ProgressOptions{.terminal = options.progress_terminal, .log_interval = options.log_interval});
  }
  storage::ResultWriterOptions writer_options;
  writer_options.batch_rows = options.batch_rows;
  writer_options.batch_seconds = options.batch_seconds;
  writer_options.elapsed_before = elapsed_before;
  writer_options.producers = summary.threads;
  if (progress) writer_options.tick = [&] { progress->update(computed.load(), failed.load()); };
  std::optional<storage::ResultWriter> writer;
  if (db) writer.emplace(std::move(*db), sweep_id, scenario.family(), scenario.result_columns(), writer_options);
  // Each thread frees the points it made (returned by the writer once stored).
  const auto deliver = [&](std::vector<storage::StoredPoint>&& points) {
    if (!writer) return;
    const int thread = omp_get_thread_num();
    writer->push(std::move(points), thread);
    (void)writer->reclaim(thread);
  };

  const auto stop_requested = [&] {
    return (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) || (writer && writer->failed());
  };
  std::atomic<bool> cut_short{false};
  double evaluate_seconds = 0.0;
  constexpr std::size_t kHandOver = 64;  // points per push to the writer
  // Shard slots per chunk: the stored points of one chunk are read at a time, and a stop
  // request is seen within one chunk's pass over points it no longer evaluates.
  constexpr std::int64_t kChunk = 1 << 16;
  std::vector<bool> chunk_stored;  // of the current chunk's slots
  bool stop_all = false;
#pragma omp parallel num_threads(summary.threads) reduction(+ : evaluate_seconds)
  {
    const std::unique_ptr<ScenarioWorkspace> workspace = scenario.make_workspace();
    std::vector<storage::StoredPoint> buffer;
    Clock::time_point last_push = Clock::now();
    for (std::int64_t chunk_begin = 0; chunk_begin < shard_slots; chunk_begin += kChunk) {
      const std::int64_t chunk_end = std::min(shard_slots, chunk_begin + kChunk);
#pragma omp single
      {
        stop_all = stop_requested();
        if (stop_all) {
          cut_short.store(true, std::memory_order_relaxed);
        } else {
          chunk_stored.assign(static_cast<std::size_t>(chunk_end - chunk_begin), false);
          if (reader) {
            for (const std::int64_t index : storage::stored_point_indices(
                     *reader, sweep_id, chunk_begin * shard_count + shard, (chunk_end - 1) * shard_count + shard, shard,
                     shard_count)) {
              chunk_stored[static_cast<std::size_t>((index - shard) / shard_count - chunk_begin)] = true;
            }
          }
        }
      }  // implicit barrier: every thread sees the same stop_all and chunk_stored
      if (stop_all) break;
#pragma omp for schedule(dynamic, 2)
      for (std::int64_t j = chunk_begin; j < chunk_end; ++j) {
        const std::int64_t index = j * shard_count + shard;
        if (chunk_stored[static_cast<std::size_t>(j - chunk_begin)]) continue;
        if (stop_requested()) {
          cut_short.store(true, std::memory_order_relaxed);
          continue;
        }
        EvaluateOptions evaluate_options;
        evaluate_options.keep_trace = spec.traces.keeps(index);
        evaluate_options.max_trace_samples = spec.traces.max_samples;
        evaluate_options.cancel = options.stop;
        storage::StoredPoint point;
        try {
          point = evaluate_point(scenario, grid.point(index), *workspace, evaluate_options);
        } catch (const std::exception& e) {  // grid expansion itself failed: a bug, but keep going
          point.index = index;
          point.outcome.status = "error";
          point.outcome.message = e.what();
        }
        if (point.outcome.status == "interrupted") {
          cut_short.store(true, std::memory_order_relaxed);
          continue;
        }
        evaluate_seconds += point.wall_seconds;
        if (point.outcome.status != "ok") failed.fetch_add(1, std::memory_order_relaxed);
        computed.fetch_add(1, std::memory_order_relaxed);
        buffer.push_back(std::move(point));
        if (buffer.size() >= kHandOver || Clock::now() - last_push > std::chrono::milliseconds(200)) {
          deliver(std::move(buffer));
          buffer.clear();
          last_push = Clock::now();
        }
      }
    }  // implicit barrier of the omp for: chunk_stored is not reused before every thread is done
    deliver(std::move(buffer));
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
  summary.interrupted = cut_short.load() || (options.stop != nullptr && options.stop->load());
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
