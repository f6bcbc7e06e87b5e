#include "sweeps/distributed/coordinator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <thread>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "engine/scenario/engine_version.hpp"
#include "storage/thread_cpu_time.hpp"
#include "sweeps/sweep_identity.hpp"

namespace ctrlsweep::distributed {
namespace {

using Clock = std::chrono::steady_clock;

void idle() { std::this_thread::sleep_for(std::chrono::microseconds(500)); }


}  // namespace

// Tells every rank in `ranks` to stop and waits up to `grace_seconds` for each one's
// final message (anything else they send meanwhile is discarded); returns the ranks
// whose final did not come.
std::vector<int> stop_and_await_finals(Communicator& communicator, std::vector<int> ranks, int exit_code,
                                       double grace_seconds) {
  for (const int r : ranks) communicator.send(r, MessageTag::kStop, encode(Stop{exit_code}));
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(grace_seconds));
  while (!ranks.empty() && Clock::now() < deadline) {
    std::optional<Message> message = communicator.poll();
    if (!message) {
      idle();
      continue;
    }
    if (message->tag == MessageTag::kResults && decode_results(message->bytes).final) {
      std::erase(ranks, message->source);
    }
  }
  return ranks;
}

std::optional<std::vector<RemoteRank>> gather_hellos(Communicator& communicator, const SweepSpec& spec,
                                                     const std::function<bool()>& stop_requested,
                                                     double grace_seconds) {
  const int size = communicator.size();
  std::vector<RemoteRank> remote;
  std::vector<bool> seen(static_cast<std::size_t>(size), false);
  const std::string hash = spec_hash(spec);
  while (static_cast<int>(remote.size()) < size - 1) {
    if (stop_requested()) {
      std::vector<int> all;
      for (int r = 1; r < size; ++r) all.push_back(r);
      (void)stop_and_await_finals(communicator, all, 130, grace_seconds);
      return std::nullopt;
    }
    auto message = communicator.poll();
    if (!message) {
      idle();
      continue;
    }
    if (message->tag != MessageTag::kHello || message->source <= 0 || message->source >= size ||
        seen[static_cast<std::size_t>(message->source)]) {
      throw MessageError(fmt::format("unexpected first message (tag {}) from rank {}", static_cast<int>(message->tag),
                                     message->source));
    }
    const Hello hello = decode_hello(message->bytes);
    if (hello.spec_hash != hash) {
      throw InputError(fmt::format("rank {} on {} loaded another sweep spec than rank 0 (spec hash {} against {}): "
                                   "every rank must read the same spec file",
                                   message->source, hello.host, hello.spec_hash.substr(0, 12), hash.substr(0, 12)));
    }
    if (hello.engine_version != kEngineVersion) {
      throw InputError(fmt::format("rank {} on {} runs engine version {}, rank 0 runs {}: install the same ctrlsweep "
                                   "on every node",
                                   message->source, hello.host, hello.engine_version, kEngineVersion));
    }
    seen[static_cast<std::size_t>(message->source)] = true;
    remote.push_back({message->source, hello.host, hello.threads});
  }
  std::sort(remote.begin(), remote.end(), [](const RemoteRank& a, const RemoteRank& b) { return a.rank < b.rank; });
  return remote;
}

CoordinatorSummary coordinate(Communicator& communicator, const PointGrid& grid, PendingPoints& pending,
                              const std::vector<RemoteRank>& remote, const CoordinatorOptions& options,
                              const std::function<void(std::vector<storage::StoredPoint>&&)>& deliver,
                              const std::function<bool()>& stop_requested, const std::function<int()>& stop_exit_code) {
  struct State {
    int threads = 1;
    std::deque<std::vector<std::int64_t>> pieces;  // sent and not answered, oldest first (ascending indices)
    bool final = false;      // its last message has arrived
    bool stop_sent = false;  // it has had its one Stop
  };
  const int size = communicator.size();
  std::vector<State> ranks(static_cast<std::size_t>(size));
  int total_threads = std::max(1, options.local_threads);
  for (const RemoteRank& r : remote) {
    ranks[static_cast<std::size_t>(r.rank)].threads = r.threads;
    total_threads += r.threads;
  }
  // Measured evaluation seconds per point, per method (0: not measured yet).
  std::vector<double> cost(grid.size() > 0 ? grid.method_of(grid.size() - 1) + 1 : 1, 0.0);

  const auto send_piece = [&](int rank, State& state) {
    for (int attempt = 0; attempt < 2; ++attempt) {  // a local thread may take the peeked point first
      const std::optional<std::int64_t> next = pending.peek();
      if (!next) return false;
      const std::size_t method = grid.method_of(*next);
      // Half a second of the rank's threads, and never fewer points than threads; a first
      // piece of a method measures its cost.
      std::int64_t n = 2 * state.threads;
      if (cost[method] > 0) n = std::max<std::int64_t>(std::llround(options.piece_seconds * state.threads / cost[method]), state.threads);
      // Balance at the end: no rank takes more than its share of half of what is left.
      const std::int64_t share = pending.remaining() * state.threads / (2 * total_threads);
      n = std::clamp<std::int64_t>(std::min(n, std::max<std::int64_t>(state.threads, share)), 1, options.max_piece_points);
      std::vector<std::int64_t> indices;
      if (pending.take(n, indices, grid.first_of_method(method + 1)) == 0) continue;
      communicator.send(rank, MessageTag::kWork, encode(Work{indices}));
      state.pieces.push_back(std::move(indices));
      return true;
    }
    return false;
  };
  const auto send_stop = [&](int rank, State& state, int exit_code) {
    if (state.stop_sent) return;
    communicator.send(rank, MessageTag::kStop, encode(Stop{exit_code}));
    state.stop_sent = true;
  };

  CoordinatorSummary summary;
  const double cpu_start = thread_cpu_seconds();
  bool stopping = false, finishing = false;
  Clock::time_point stop_deadline{};
  for (;;) {
    if (!stopping && stop_requested()) {
      stopping = true;
      stop_deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(options.stop_grace_seconds));
      const int code = stop_exit_code();
      for (const RemoteRank& r : remote) send_stop(r.rank, ranks[static_cast<std::size_t>(r.rank)], code);
    }
    if (!stopping && !finishing) {
      bool busy = false;
      for (const RemoteRank& r : remote) {
        State& state = ranks[static_cast<std::size_t>(r.rank)];
        if (state.final) continue;
        while (state.pieces.size() < 2 && send_piece(r.rank, state)) {
        }
        busy = busy || !state.pieces.empty();
      }
      if (!busy && !pending.peek()) {  // nothing left for anyone: say so once
        finishing = true;
        for (const RemoteRank& r : remote) send_stop(r.rank, ranks[static_cast<std::size_t>(r.rank)], 0);
      }
    }
    const bool all_final =
        std::all_of(remote.begin(), remote.end(), [&](const RemoteRank& r) { return ranks[static_cast<std::size_t>(r.rank)].final; });
    if (all_final) break;
    if (stopping && Clock::now() > stop_deadline) {
      for (const RemoteRank& r : remote) {
        if (!ranks[static_cast<std::size_t>(r.rank)].final) summary.unresponsive_ranks.push_back(r.rank);
      }
      break;
    }
    std::optional<Message> message = communicator.poll();
    if (!message) {
      idle();
      continue;
    }
    const int source = message->source;
    if (message->tag != MessageTag::kResults || source <= 0 || source >= size || ranks[static_cast<std::size_t>(source)].final) {
      throw MessageError(fmt::format("unexpected message (tag {}) from rank {}", static_cast<int>(message->tag), source));
    }
    Results results = decode_results(message->bytes);
    State& state = ranks[static_cast<std::size_t>(source)];
    // A piece's answer (a final message may also be one, with the points done before a stop).
    if (!results.points.empty() || !results.final) {
      if (state.pieces.empty()) throw MessageError(fmt::format("rank {} answered a piece it was not sent", source));
      const std::vector<std::int64_t>& piece = state.pieces.front();
      for (storage::StoredPoint& p : results.points) {
        if (!std::binary_search(piece.begin(), piece.end(), p.index)) {
          throw MessageError(fmt::format("rank {} sent point {}, which its piece does not hold", source, p.index));
        }
        if (p.outcome.cells.size() != options.result_columns) {
          throw MessageError(fmt::format("rank {} sent point {} with {} result cells for {} columns", source, p.index,
                                         p.outcome.cells.size(), options.result_columns));
        }
        p.rank = source;
      }
      state.pieces.pop_front();
    }
    if (results.final) {
      state.final = true;
      if (!state.pieces.empty() && !stopping) summary.abandoned_ranks.push_back(source);
      send_stop(source, state, 130);  // a rank that stopped by itself: answer its final
    }
    // Cost per point of each method in this piece: the newest measure counts half.
    std::vector<std::pair<double, std::int64_t>> measured(cost.size(), {0.0, 0});
    for (const storage::StoredPoint& p : results.points) {
      auto& [seconds, count] = measured[grid.method_of(p.index)];
      seconds += p.wall_seconds;
      ++count;
    }
    for (std::size_t m = 0; m < cost.size(); ++m) {
      if (measured[m].second == 0) continue;
      const double piece = std::max(1e-9, measured[m].first / static_cast<double>(measured[m].second));
      cost[m] = cost[m] > 0 ? 0.5 * (cost[m] + piece) : piece;
    }
    summary.received += static_cast<std::int64_t>(results.points.size());
    if (!results.points.empty()) deliver(std::move(results.points));
  }
  summary.cpu_seconds = thread_cpu_seconds() - cpu_start;
  return summary;
}

}  // namespace ctrlsweep::distributed
