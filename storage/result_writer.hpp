#pragma once
// ResultWriter: the single writer of a sweep's results. Workers hand it finished points
// through a bounded queue (push blocks while the queue is full, so memory stays flat
// however many points a sweep has); its own thread inserts them in batched BEGIN
// IMMEDIATE transactions, committing every `batch_rows` rows or `batch_seconds`,
// whichever comes first, and updates the sweep's elapsed time in the same transaction.
// A point already stored (another process of the same sweep got there first) is left
// as it is: nothing committed is ever replaced.
//
// Not copyable or movable (owns a thread). close() drains the queue, commits and joins;
// it rethrows a storage failure, which also makes failed() true so that workers stop.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/scenario/scenario.hpp"
#include "storage/database.hpp"

namespace ctrlsweep::storage {

struct StoredPoint {
  std::int64_t index = 0;
  std::string key;
  std::string method;
  std::string params_json;
  PointOutcome outcome;
  double wall_seconds = 0.0;
  int rank = 0;  // the MPI rank that computed it (0 without MPI); its host: ResultWriterOptions
};

struct ResultWriterOptions {
  int batch_rows = 4096;
  double batch_seconds = 0.5;
  int queue_batches = 64;  // bound on the queue, in pushed batches
  // Bound on the queue in rows (a point plus its trace samples): what a stop waits for
  // the writer to commit stays a fraction of a second even for trace-heavy sweeps.
  std::int64_t queue_rows = 100'000;
  int producers = 1;       // threads that push (see push())
  double elapsed_before = 0.0;  // the sweep's elapsed time from earlier runs
  // Host name of each rank (index = StoredPoint::rank), stored with every point; a rank
  // without an entry stores NULL.
  std::vector<std::string> rank_hosts;
  std::function<void()> tick;   // called from the writer thread about every 0.1 s
};

struct ResultWriterSummary {
  std::int64_t inserted = 0;        // points newly stored
  std::int64_t already_stored = 0;  // points skipped because present
  std::int64_t transactions = 0;
  double storage_seconds = 0.0;     // wall time spent inside SQLite (includes waiting for a core)
  double storage_cpu_seconds = 0.0; // the writer thread's CPU time
};

class ResultWriter {
 public:
  ResultWriter(Database db, std::int64_t sweep_id, Family family, const std::vector<ResultColumn>& columns,
               ResultWriterOptions options);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  // `producer` (0 .. producers-1) names the pushing thread: the points it pushed come back
  // to it through reclaim() once stored, so that their memory is freed by the thread that
  // allocated it (a free into another thread's malloc arena takes that arena's lock, which
  // the allocating worker is contending for).
  void push(std::vector<StoredPoint>&& points, int producer = 0);
  std::vector<std::vector<StoredPoint>> reclaim(int producer);
  ResultWriterSummary close();
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  std::int64_t committed() const { return committed_.load(std::memory_order_relaxed); }

 private:
  void loop();
  void insert(const StoredPoint& point);
  void commit();

  Database db_;
  std::int64_t sweep_id_;
  std::size_t column_count_;
  ResultWriterOptions options_;
  struct Batch {
    int producer = 0;
    std::vector<StoredPoint> points;
  };
  Statement insert_result_, insert_trace_, update_sweep_;
  std::chrono::steady_clock::time_point started_;

  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<Batch> queue_;
  std::int64_t queued_rows_ = 0;
  std::vector<std::vector<std::vector<StoredPoint>>> spent_;  // per producer, stored batches
  bool closing_ = false;

  bool in_transaction_ = false;
  int rows_in_transaction_ = 0;
  std::chrono::steady_clock::time_point transaction_started_;
  ResultWriterSummary summary_;
  std::atomic<bool> failed_{false};
  std::atomic<std::int64_t> committed_{0};
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace ctrlsweep::storage
