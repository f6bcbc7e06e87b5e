#include "storage/result_writer.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "storage/thread_cpu_time.hpp"

namespace ctrlsweep::storage {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}


// One row per point: its identity and its results. A point already stored (a resumed
// run racing a merge, a shard written twice) is left as it is.
std::string result_insert_sql(Family family, const std::vector<ResultColumn>& columns) {
  std::string names =
      "row_id, sweep_id, point_index, point_key, point_method, params, status, message, steps, "
      "rhs_evaluations, wall_seconds, host, rank";
  std::string values = "?,?,?,?,?,?,?,?,?,?,?,?,?";
  for (const ResultColumn& c : columns) {
    names += fmt::format(", \"{}\"", c.name);
    values += ",?";
  }
  return fmt::format("INSERT INTO {} ({}) VALUES ({}) ON CONFLICT DO NOTHING", results_table(family), names,
                     values);
}

}  // namespace

ResultWriter::ResultWriter(Database db, std::int64_t sweep_id, Family family,
                           const std::vector<ResultColumn>& columns, ResultWriterOptions options)
    : db_(std::move(db)),
      sweep_id_(sweep_id),
      column_count_(columns.size()),
      options_(std::move(options)),
      insert_result_(db_.prepare(result_insert_sql(family, columns))),
      insert_trace_(db_.prepare("INSERT INTO traces (sweep_id, point_index, signal, sample, t, value) "
                                "VALUES (?,?,?,?,?,?)")),
      update_sweep_(db_.prepare("UPDATE sweeps SET elapsed_seconds = ?, updated_at = ? WHERE id = ?")),
      started_(Clock::now()) {
  spent_.resize(static_cast<std::size_t>(std::max(1, options_.producers)));
  thread_ = std::thread([this] { loop(); });
}

ResultWriter::~ResultWriter() {
  if (thread_.joinable()) {
    try {
      close();
    } catch (...) {  // a destructor must not throw; close() reported nothing to anyone
    }
  }
}

void ResultWriter::push(std::vector<StoredPoint>&& points, int producer) {
  if (points.empty()) return;
  std::unique_lock lock(mutex_);
  std::int64_t rows = 0;
  for (const StoredPoint& p : points) {
    ++rows;
    for (const auto& sample : p.outcome.trace.samples) rows += static_cast<std::int64_t>(sample.size()) - 1;
  }
  not_full_.wait(lock, [this] {
    const bool room = static_cast<int>(queue_.size()) < options_.queue_batches &&
                      (queue_.empty() || queued_rows_ < options_.queue_rows);
    return room || failed_.load();
  });
  if (failed_.load()) return;  // close() reports the error
  queued_rows_ += rows;
  queue_.push_back(Batch{producer, std::move(points)});
  not_empty_.notify_one();
}

std::vector<std::vector<StoredPoint>> ResultWriter::reclaim(int producer) {
  std::lock_guard lock(mutex_);
  if (producer < 0 || producer >= static_cast<int>(spent_.size())) return {};
  return std::exchange(spent_[static_cast<std::size_t>(producer)], {});
}

ResultWriterSummary ResultWriter::close() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  not_empty_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(error_);
  return summary_;
}

void ResultWriter::insert(const StoredPoint& p) {
  const PointOutcome& o = p.outcome;
  if (o.cells.size() != column_count_) {
    throw std::logic_error(fmt::format("point {}: {} result cells for {} columns", p.index, o.cells.size(),
                                       column_count_));
  }
  // The point outlives the statement's execution: bind its text in place.
  if (p.index < 0 || p.index >= kPointsPerSweep) {
    throw std::logic_error(fmt::format("point index {} outside [0, 2^32)", p.index));
  }
  insert_result_.bind(1, point_row_id(sweep_id_, p.index)).bind(2, sweep_id_).bind(3, p.index);
  insert_result_.bind_static(4, p.key).bind_static(5, p.method).bind_static(6, p.params_json);
  insert_result_.bind_static(7, o.status);
  if (o.message.empty()) insert_result_.bind_null(8);
  else insert_result_.bind_static(8, o.message);
  insert_result_.bind(9, static_cast<std::int64_t>(o.steps)).bind(10, static_cast<std::int64_t>(o.rhs_evaluations));
  insert_result_.bind(11, p.wall_seconds);
  if (p.rank >= 0 && p.rank < static_cast<int>(options_.rank_hosts.size())) {
    insert_result_.bind_static(12, options_.rank_hosts[static_cast<std::size_t>(p.rank)]);
  } else {
    insert_result_.bind_null(12);
  }
  insert_result_.bind(13, static_cast<std::int64_t>(p.rank));
  int index = 14;
  for (const Cell& cell : o.cells) {
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, std::monostate>) insert_result_.bind_null(index);
          else if constexpr (std::is_same_v<T, long long>) insert_result_.bind(index, static_cast<std::int64_t>(v));
          else if constexpr (std::is_same_v<T, std::string>) insert_result_.bind_static(index, v);
          else insert_result_.bind(index, v);
        },
        cell);
    ++index;
  }
  insert_result_.run();
  if (db_.changes() == 0) {
    ++summary_.already_stored;
    return;
  }
  for (std::size_t s = 0; s < o.trace.signals.size(); ++s) {
    for (std::size_t k = 0; k < o.trace.samples.size(); ++k) {
      const std::vector<double>& row = o.trace.samples[k];
      insert_trace_.bind(1, sweep_id_).bind(2, p.index).bind_static(3, o.trace.signals[s]);
      insert_trace_.bind(4, static_cast<std::int64_t>(k)).bind(5, row[0]);
      if (std::isnan(row[s + 1])) insert_trace_.bind_null(6);
      else insert_trace_.bind(6, row[s + 1]);
      insert_trace_.run();
    }
  }
  ++summary_.inserted;
}

void ResultWriter::commit() {
  update_sweep_.bind(1, options_.elapsed_before + seconds_since(started_)).bind(2, utc_now()).bind(3, sweep_id_);
  update_sweep_.run();
  db_.execute("COMMIT");
  in_transaction_ = false;
  ++summary_.transactions;
  committed_.fetch_add(rows_in_transaction_, std::memory_order_relaxed);
  rows_in_transaction_ = 0;
}

void ResultWriter::loop() {
  const double cpu_start = thread_cpu_seconds();
  try {
    // A larger page cache keeps the B-tree pages of a long sweep's tables in memory.
    db_.execute("PRAGMA cache_size = -8192");
    for (;;) {
      std::deque<Batch> work;
      bool closing = false;
      {
        std::unique_lock lock(mutex_);
        not_empty_.wait_for(lock, std::chrono::milliseconds(100), [this] { return !queue_.empty() || closing_; });
        work.swap(queue_);
        queued_rows_ = 0;
        closing = closing_;
      }
      not_full_.notify_all();
      if (!work.empty()) {
        const Clock::time_point t0 = Clock::now();
        for (const auto& batch : work) {
          for (const StoredPoint& p : batch.points) {
            if (!in_transaction_) {
              db_.execute("BEGIN IMMEDIATE");
              in_transaction_ = true;
              transaction_started_ = Clock::now();
            }
            insert(p);
            if (++rows_in_transaction_ >= options_.batch_rows) commit();
          }
        }
        summary_.storage_seconds += seconds_since(t0);
        // Stored: hand the points back to the threads that made them (see push()).
        std::lock_guard lock(mutex_);
        for (auto& batch : work) {
          const auto owner = static_cast<std::size_t>(std::clamp(batch.producer, 0, static_cast<int>(spent_.size()) - 1));
          spent_[owner].push_back(std::move(batch.points));
        }
      }
      if (in_transaction_ && (closing || seconds_since(transaction_started_) >= options_.batch_seconds)) {
        const Clock::time_point t0 = Clock::now();
        commit();
        summary_.storage_seconds += seconds_since(t0);
      }
      if (options_.tick) options_.tick();
      if (closing) {
        std::lock_guard lock(mutex_);
        if (queue_.empty() && !in_transaction_) break;
      }
    }
    summary_.storage_cpu_seconds = thread_cpu_seconds() - cpu_start;
  } catch (...) {
    error_ = std::current_exception();
    if (in_transaction_) {
      try {
        db_.execute("ROLLBACK");
      } catch (...) {  // the connection closes with the writer; SQLite rolls back then
      }
    }
    failed_.store(true);
    not_full_.notify_all();
  }
}

}  // namespace ctrlsweep::storage
