// ctrlsweep run, status, query, merge: sweeps into an SQLite results database.
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "engine/common/input_error.hpp"
#include "engine/scenario/parameter_schema.hpp"
#include "reports/csv_field.hpp"
#include "engine/common/closest_name.hpp"
#include "storage/merge.hpp"
#include "storage/read_only_query.hpp"
#include "storage/schema.hpp"
#include "storage/sweep_store.hpp"
#include "sweeps/cli/commands.hpp"
#include "sweeps/cli/exit_codes.hpp"
#include "sweeps/cli/json_output.hpp"
#include "sweeps/cli/number_validators.hpp"
#include "sweeps/cli/text_table.hpp"
#include "sweeps/cost_estimate.hpp"
#include "sweeps/distributed/mpi_launch.hpp"
#include "sweeps/point_grid.hpp"
#include "sweeps/point_reuse.hpp"
#include "sweeps/progress_reporter.hpp"
#include "sweeps/run_owner.hpp"
#include "sweeps/stop_signal.hpp"
#include "sweeps/sweep_identity.hpp"
#include "sweeps/sweep_runner.hpp"
#include "sweeps/sweep_spec.hpp"

namespace ctrlsweep::cli {
namespace {

// "i/N" with 0 <= i < N.
std::pair<int, int> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  int index = -1, count = 0;
  if (slash != std::string::npos) {
    try {
      std::size_t used_i = 0, used_n = 0;
      index = std::stoi(text.substr(0, slash), &used_i);
      count = std::stoi(text.substr(slash + 1), &used_n);
      if (used_i != slash || used_n != text.size() - slash - 1) index = -1;
    } catch (const std::exception&) {
      index = -1;
    }
  }
  if (index < 0 || count < 1 || index >= count) {
    throw InputError(fmt::format("--shard '{}': expected i/N with 0 <= i < N (e.g. 0/4)", text));
  }
  return {index, count};
}

std::string percent(double part, double whole) {
  return whole > 0 ? fmt::format("{:.1f} %", 100.0 * part / whole) : "-";
}

// "0.042 s", "12.3 s", "0:04:05" (durations of a minute or more).
std::string seconds_text(double seconds) {
  return seconds < 60.0 ? fmt::format("{:.2g} s", seconds) : format_duration(seconds);
}

// `run --check`: the spec against the results file (when --db names one), then a timed
// sample of each method's points. Prints text, or with `json` one JSON object (the same
// facts: spec, file, estimate), and throws InputError where the run would fail (another
// grid under the sweep's name).
void check_run(const SweepSpec& spec, const std::string& spec_path, const std::string& db_path, int shard,
               int shard_count, int threads, bool estimate, bool json, std::ostream& out) {
  const PointGrid grid(spec);
  const std::size_t methods = spec.methods.size();
  std::vector<std::int64_t> to_compute(methods);
  for (std::size_t m = 0; m < methods; ++m) {
    const std::int64_t first = grid.first_of_method(m);
    to_compute[m] = shard_points_in(first, first + grid.points_per_method() - 1, shard, shard_count);
  }
  const std::int64_t shard_total = std::accumulate(to_compute.begin(), to_compute.end(), std::int64_t{0});
  std::string file_line;
  Json file = nullptr;
  // A run's fixed cost: starting the program and reading the spec (what this process has
  // used so far), and opening the results file (its schema checked, or created, which
  // SQLite parses), timed here on the file itself or on a new schema in memory and
  // counted twice (a run opens it for writing and again at the end).
  rusage used{};
  getrusage(RUSAGE_SELF, &used);
  const double program_start = static_cast<double>(used.ru_utime.tv_sec + used.ru_stime.tv_sec) +
                               1e-6 * static_cast<double>(used.ru_utime.tv_usec + used.ru_stime.tv_usec);
  double open_seconds = 0.0;
  const auto timed = [&](const auto& open) {
    const auto started = std::chrono::steady_clock::now();
    auto opened = open();
    open_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return opened;
  };
  std::error_code ec;
  const bool exists = !db_path.empty() && std::filesystem::exists(db_path, ec);
  if (!db_path.empty() && !exists) {  // the run's own check: it creates the file, not its folder
    const std::filesystem::path parent = std::filesystem::path(db_path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw InputError(fmt::format("--db {}: no such directory '{}'", db_path, parent.string()));
    }
  }
  // An empty file, or an SQLite file without any table, is what a run creates the schema
  // in, as in a new one.
  const bool empty = exists && std::filesystem::is_regular_file(db_path, ec) &&
                     (std::filesystem::file_size(db_path, ec) == 0 || storage::has_no_schema(db_path));
  if (!exists || empty) {
    (void)timed([] {
      storage::Database memory(":memory:", storage::Database::Mode::kReadWriteCreate);
      storage::migrate(memory);
      return true;
    });
  }
  if (!db_path.empty() && (!exists || empty)) {
    file_line = fmt::format("{}: {}; the run creates the schema and computes all {} points{}", db_path,
                            exists ? "an empty file" : "no such file yet", shard_total,
                            shard_count > 1 ? " of the shard" : "");
    file = {{"path", db_path}, {"state", exists ? "empty" : "absent"}, {"stored", 0}, {"reusable", 0},
            {"to_compute", shard_total}};
  } else if (!db_path.empty()) {
    storage::Database db =
        timed([&] { return storage::open_results_database_readonly(db_path, /*accept_older_schema=*/true); });
    if (const int version = storage::schema_version(db); version < storage::kSchemaVersion) {
      file_line = fmt::format("{}: schema version {}; the run first migrates it to version {} (stored points are "
                              "counted once it has)",
                              db_path, version, storage::kSchemaVersion);
      file = {{"path", db_path}, {"state", "older_schema"}, {"schema_version", version}, {"stored", nullptr},
              {"reusable", nullptr}, {"to_compute", nullptr}};
    } else {
      // The same identity check as the run's, so a conflict is reported before anything runs.
      const std::optional<std::int64_t> id = storage::find_compatible_sweep(db, sweep_definition(spec, grid.size()));
      std::int64_t stored = 0;
      if (id) {
        for (std::size_t m = 0; m < methods; ++m) {
          const std::int64_t first = grid.first_of_method(m);
          const std::int64_t here =
              storage::count_stored_points(db, *id, shard, shard_count, first, first + grid.points_per_method() - 1);
          to_compute[m] -= here;
          stored += here;
        }
      }
      const std::vector<std::int64_t> reusable = count_reusable_points(
          db, id.value_or(0), spec, grid, {.shard = shard, .shard_count = shard_count, .threads = threads, .stop_requested = {}});
      for (std::size_t m = 0; m < methods; ++m) to_compute[m] -= reusable[m];
      file_line = fmt::format(
          "{}: {}; {} already stored, {} can be copied from other sweeps of the file, {} to compute", db_path,
          id ? fmt::format("sweep {} is in the file (same grid: the run resumes it)", spec.name)
             : fmt::format("sweep {} is new to the file", spec.name),
          stored, std::accumulate(reusable.begin(), reusable.end(), std::int64_t{0}),
          std::accumulate(to_compute.begin(), to_compute.end(), std::int64_t{0}));
      file = {{"path", db_path},
              {"state", id ? "resumes" : "new_sweep"},
              {"stored", stored},
              {"reusable", std::accumulate(reusable.begin(), reusable.end(), std::int64_t{0})},
              {"to_compute", std::accumulate(to_compute.begin(), to_compute.end(), std::int64_t{0})}};
    }
  }
  const double startup = program_start + 2.0 * open_seconds;
  Json j;
  j["spec"] = spec_path;
  j["sweep"] = spec.name;
  j["scenario"] = std::string(spec.scenario->name());
  j["methods"] = Json::array();
  for (const ParameterValue& m : spec.methods) j["methods"].push_back(m.text);
  j["total_points"] = grid.size();
  j["shard"] = fmt::format("{}/{}", shard, shard_count);
  j["shard_points"] = shard_total;
  j["file"] = file;
  j["estimate"] = nullptr;
  std::ostringstream text;
  text << fmt::format("{}: sweep {} ({}), {} method{}, {} points{}: OK\n", spec_path, spec.name, spec.scenario->name(),
                      methods, methods == 1 ? "" : "s", grid.size(), shard_count > 1 ? fmt::format(" ({} in shard {}/{})", shard_total, shard, shard_count) : "");
  if (!file_line.empty()) text << file_line << "\n";
  const auto print = [&] { out << (json ? j.dump(2) + "\n" : text.str()); };
  if (!estimate) return print();
  const std::int64_t remaining = std::accumulate(to_compute.begin(), to_compute.end(), std::int64_t{0});
  if (remaining == 0) {
    text << fmt::format("nothing to compute: the run only opens and closes the file ({})\n", seconds_text(startup));
    j["estimate"] = {{"to_compute", 0}, {"startup_seconds", startup}, {"wall_seconds", startup}};
    return print();
  }
  const CostEstimate cost = estimate_cost(spec, grid);
  TextTable table({"method", "to compute", "sampled", "s/point", "CPU (s)"});
  Json per_method = Json::array();
  for (std::size_t m = 0; m < methods; ++m) {
    const MethodCost& c = cost.methods[m];
    table.add_row({c.method, std::to_string(to_compute[m]), std::to_string(c.samples), format_number(c.seconds_per_point, 3),
                   format_number(static_cast<double>(to_compute[m]) * c.seconds_per_point, 3)});
    per_method.push_back({{"method", c.method},
                          {"to_compute", to_compute[m]},
                          {"sampled", c.samples},
                          {"seconds_per_point", json_number(c.seconds_per_point)},
                          {"cpu_seconds", json_number(static_cast<double>(to_compute[m]) * c.seconds_per_point)}});
  }
  const double cpu = cost.cpu_seconds(to_compute), storage = cost.storage_seconds(to_compute);
  const int parallel = parallel_threads(threads);
  const double wall = startup + cost.wall_seconds(threads, to_compute);
  text << fmt::format("estimate from {} sampled points ({:.2f} s):\n", cost.samples, cost.sampling_seconds)
       << table.render()
       << fmt::format("expected wall time on {} thread{}: {} ({} of computation, {} of storage, {} to start and to open "
                      "and close the file; about {:.0f} points/s), on idle cores: on a loaded machine the wall time "
                      "grows, the CPU time does not\n",
                      parallel, parallel == 1 ? "" : "s", seconds_text(wall), seconds_text(cpu), seconds_text(storage),
                      seconds_text(startup), wall > 0 ? static_cast<double>(remaining) / wall : 0.0);
  j["estimate"] = {{"to_compute", remaining},
                   {"sampled", cost.samples},
                   {"sampling_seconds", json_number(cost.sampling_seconds)},
                   {"methods", per_method},
                   {"threads", parallel},
                   {"cpu_seconds", json_number(cpu)},
                   {"storage_seconds", json_number(storage)},
                   {"startup_seconds", json_number(startup)},
                   {"wall_seconds", json_number(wall)}};
  print();
}

}  // namespace

void build_run_command(CLI::App& run, const CommandContext& context) {
  std::ostream& out = context.out;
  std::ostream& err = context.err;
  int& exit_code = context.exit_code;
  struct Options {
    std::string spec, db, shard = "0/1";
    int threads = 0;
    double log_interval = 10.0;
    bool quiet = false, json = false, check = false, no_estimate = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = &run;
  cmd->add_option("spec", o->spec, "sweep spec (TOML)")->required();
  CLI::Option* db = cmd->add_option("--db", o->db, "SQLite results database (created if missing; required unless --check)");
  CLI::Option* check = cmd->add_flag("--check", o->check,
                "validate the spec, print its size and a cost estimate from a timed sample of each method's points; "
                "with --db also check it against that file (a different grid under the name, points already stored "
                "or reusable). Runs no sweep and writes nothing");
  cmd->add_flag("--no-estimate", o->no_estimate, "with --check: skip the timed sample")->needs(check);
  cmd->add_option("--threads", o->threads, "OpenMP threads, 1 to 1024; 0 (the default): OMP_NUM_THREADS or all cores")
      ->check(whole_number(0, 1024));
  cmd->add_option("--shard", o->shard, "compute only the points with index % N == i (i/N)")->capture_default_str();
  cmd->add_option("--log-interval", o->log_interval, "seconds between progress lines when not on a terminal")
      ->check(finite_number(true))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->add_flag("--json", o->json, "print the run summary (with --check: the check and the estimate) as JSON");
  (void)db;
  cmd->callback([o, &out, &err, &exit_code] {
    // First: a stop signal that arrives while a large spec is read (or, under MPI, while
    // the ranks start) is a stop, not the end of the process.
    const StopSignal stop;
    const auto [shard_index, shard_count] = parse_shard(o->shard);
    const SweepSpec spec = load_sweep_spec(o->spec);  // validated before the database is touched
    const auto print_warnings = [&] {
      for (const std::string& w : spec.warnings) err << "ctrlsweep: warning: " << w << "\n";
    };
    if (o->check) {
      print_warnings();
      check_run(spec, o->spec, o->db, shard_index, shard_count, o->threads > 0 ? o->threads : omp_get_max_threads(),
                !o->no_estimate, o->json, out);
      return;
    }
    if (o->db.empty()) throw InputError("run: --db FILE is required (or --check)");
    // Under an MPI launcher with more than one rank, MPI is started (and only then: a
    // plain run loads no MPI library). Only rank 0 prints; the others compute.
    std::unique_ptr<distributed::Communicator> communicator;
    if (const std::optional<int> ranks = distributed::launched_world_size(); ranks && *ranks > 1) {
      communicator = distributed::start_mpi();
    }
    const bool rank_zero = communicator == nullptr || communicator->rank() == 0;
    if (rank_zero) print_warnings();
    RunOptions options;
    options.threads = o->threads;
    options.shard_index = shard_index;
    options.shard_count = shard_count;
    options.stop = &stop.flag();
    options.log_interval = o->log_interval;
    options.communicator = communicator.get();
    if (!o->quiet && rank_zero) {
      options.progress = &err;
      options.progress_terminal = &err == &std::cerr && isatty(STDERR_FILENO);
    }
    const RunSummary s = run_sweep(spec, o->db, options);
    // Every rank ends MPI in order, after a stop too: a worker that exited first would make
    // the launcher kill rank 0 while it commits. Not with a rank that did not answer the
    // stop (rank 0 then exits without it, and the launcher ends the job), nor after an
    // error (no rank gets here: the launcher stops the job when the failing rank exits).
    if (communicator && s.unresponsive_ranks.empty() && !communicator->finalize()) {
      err << "ctrlsweep: MPI messages were still in flight at the end; exiting without MPI_Finalize\n";
    }
    if (!rank_zero) {
      if (s.interrupted) exit_code = kExitInterrupted;
      return;
    }
    if (o->json) {
      Json j;
      j["sweep"] = s.sweep;
      j["scenario"] = std::string(spec.scenario->name());
      j["total_points"] = s.total_points;
      j["shard"] = o->shard;
      j["shard_points"] = s.shard_points;
      j["already_stored"] = s.already_stored;
      j["reused"] = s.reused;
      j["stored_by_another_run"] = s.skipped_present;
      j["computed"] = s.computed;
      j["failed"] = s.failed;
      j["interrupted"] = s.interrupted;
      j["threads"] = s.threads;
      j["ranks"] = s.ranks;
      if (s.ranks > 1) {
        j["received_from_other_ranks"] = s.received;
        j["coordinator_cpu_seconds"] = s.coordinator_cpu_seconds;
      }
      j["wall_seconds"] = s.wall_seconds;
      j["storage_seconds"] = s.storage_seconds;
      j["storage_cpu_seconds"] = s.storage_cpu_seconds;
      j["evaluate_seconds"] = s.evaluate_seconds;
      j["transactions"] = s.transactions;
      out << j.dump(2) << "\n";
    } else {
      const std::int64_t stored = s.already_stored + s.reused + s.computed;
      out << fmt::format("sweep {} ({}): {} points{}; {} already stored, {} reused from other sweeps{}, {} computed "
                         "({} failed) in {:.2f} s on {} "
                         "threads{} ({:.0f} points/s); storage {:.3f} s CPU ({} of wall)\n",
                         s.sweep, spec.scenario->name(), s.total_points,
                         shard_count > 1 ? fmt::format(", shard {} has {}", o->shard, s.shard_points) : "",
                         s.already_stored, s.reused,
                         s.skipped_present > 0
                             ? fmt::format(" (and {} stored by another run while this one computed them)", s.skipped_present)
                             : "",
                         s.computed, s.failed, s.wall_seconds, s.threads,
                         s.ranks > 1 ? fmt::format(" in {} MPI ranks", s.ranks) : "",
                         s.wall_seconds > 0 ? static_cast<double>(s.computed) / s.wall_seconds : 0.0,
                         s.storage_cpu_seconds, percent(s.storage_cpu_seconds, s.wall_seconds));
      if (s.interrupted) {
        if (!s.abandoned_ranks.empty()) {
          out << fmt::format("rank(s) {} stopped with work in hand (a signal to them alone); their points were not "
                             "computed\n",
                             fmt::join(s.abandoned_ranks, ", "));
        }
        if (!s.unresponsive_ranks.empty()) {
          out << fmt::format("rank(s) {} did not answer the stop in time; their points in flight were not stored\n",
                             fmt::join(s.unresponsive_ranks, ", "));
        }
        out << fmt::format("interrupted: {} of {} points stored; run the same command to resume\n", stored,
                           s.shard_points);
      }
    }
    if (s.interrupted) exit_code = kExitInterrupted;
  });
}

void build_status_command(CLI::App& status, const CommandContext& context) {
  std::ostream& out = context.out;
  struct Options {
    std::string db;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = &status;
  cmd->add_option("--db", o->db, "SQLite results database")->required();
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &out] {
    const storage::Database db = storage::open_results_database_readonly(o->db);
    const std::vector<storage::SweepProgress> all = storage::sweep_progress(db);
    if (o->json) {
      Json list = Json::array();
      for (const auto& p : all) {
        list.push_back({{"sweep", p.name}, {"scenario", p.scenario}, {"family", p.family}, {"status", displayed_status(p)},
                        {"total", p.total}, {"done", p.ok}, {"failed", p.failed}, {"reused", p.reused},
                        {"pending", p.pending()},
                        {"elapsed_seconds", p.elapsed_seconds}, {"rate", p.rate()}, {"threads", p.threads},
                        {"host", p.host}, {"created_at", p.created_at}, {"updated_at", p.updated_at},
                        {"finished_at", p.finished_at.empty() ? Json(nullptr) : Json(p.finished_at)}});
      }
      // Text that is not valid UTF-8 (a host name in a crafted file) is written with U+FFFD.
      out << list.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
      return;
    }
    if (all.empty()) {
      out << o->db << ": no sweeps\n";
      return;
    }
    TextTable table({"sweep", "scenario", "status", "done", "failed", "reused", "pending", "total", "elapsed",
                     "rate (pt/s)", "updated (UTC)"});
    for (const auto& p : all) {
      table.add_row({p.name, p.scenario, displayed_status(p), std::to_string(p.ok), std::to_string(p.failed),
                     std::to_string(p.reused), std::to_string(p.pending()), std::to_string(p.total), format_duration(p.elapsed_seconds),
                     format_number(p.rate(), 4), p.updated_at});
    }
    out << table.render();
  });
}

namespace {

std::string cell_text(const storage::QueryCell& cell, bool compact) {
  return std::visit(
      [compact](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) return compact ? "NULL" : "";
        else if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>) return compact ? format_number(v, 8) : canonical_number(v);
        else return v;
      },
      cell);
}

class TableSink final : public storage::RowSink {
 public:
  explicit TableSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override { table_ = std::make_unique<TextTable>(columns); }
  void row(const std::vector<storage::QueryCell>& cells) override {
    std::vector<std::string> texts;
    for (const auto& c : cells) texts.push_back(cell_text(c, true));
    table_->add_row(std::move(texts));
  }
  void end() override { out_ << table_->render(); }

 private:
  std::ostream& out_;
  std::unique_ptr<TextTable> table_;
};

class CsvSink final : public storage::RowSink {
 public:
  explicit CsvSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << reports::csv_text_field(columns[i]);
    out_ << "\n";
  }
  void row(const std::vector<storage::QueryCell>& cells) override {
    for (std::size_t i = 0; i < cells.size(); ++i) {
      // Text (from the file) made safe to print and to open in a spreadsheet; numbers as they are.
      out_ << (i ? "," : "")
           << (std::holds_alternative<std::string>(cells[i]) ? reports::csv_text_field(std::get<std::string>(cells[i]))
                                                              : reports::csv_field(cell_text(cells[i], false)));
    }
    out_ << "\n";
  }
  void end() override {}

 private:
  std::ostream& out_;
};

// One JSON array of row objects per statement, one array per line.
class JsonSink final : public storage::RowSink {
 public:
  explicit JsonSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override {
    columns_ = columns;
    first_ = true;
    out_ << "[";
  }
  void row(const std::vector<storage::QueryCell>& cells) override {
    Json o = Json::object();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      o[columns_[i]] = std::visit(
          [](const auto& v) -> Json {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::monostate>) return nullptr;
            else if constexpr (std::is_same_v<T, double>) return json_number(v);
            else return v;
          },
          cells[i]);
    }
    // Text that is not valid UTF-8 (a crafted file) is written with U+FFFD, not refused
    // half-way through the array.
    out_ << (first_ ? "\n  " : ",\n  ") << o.dump(-1, ' ', false, Json::error_handler_t::replace);
    first_ = false;
  }
  void end() override { out_ << (first_ ? "]\n" : "\n]\n"); }

 private:
  std::ostream& out_;
  std::vector<std::string> columns_;
  bool first_ = true;
};

}  // namespace

void build_query_command(CLI::App& query, const CommandContext& context) {
  std::ostream& out = context.out;
  struct Options {
    std::string db, sql, format = "table";
    double time_limit = 0.0, memory_limit_mb = 0.0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = &query;
  cmd->add_option("--db", o->db, "SQLite results database")->required();
  cmd->add_option("sql", o->sql, "SQL (SELECT ...; several statements allowed)")->required();
  cmd->add_option("--time-limit", o->time_limit, "stop the query after this many seconds (default: no limit)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--memory-limit", o->memory_limit_mb, "stop the query when SQLite needs more MiB (default: no limit)")
      ->check(finite_number())
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_option("--format", o->format, "table | csv | json")
      ->check(CLI::Validator(
          [](const std::string& value) -> std::string {
            if (value == "table" || value == "csv" || value == "json") return "";
            return unknown_name("format", value, {"table", "csv", "json"});
          },
          "table | csv | json"))
      ->capture_default_str();
  cmd->callback([o, &out] {
    storage::Database db = storage::open_results_database_readonly(o->db);
    std::unique_ptr<storage::RowSink> sink;
    if (o->format == "csv") sink = std::make_unique<CsvSink>(out);
    else if (o->format == "json") sink = std::make_unique<JsonSink>(out);
    else sink = std::make_unique<TableSink>(out);
    storage::QueryLimits limits;
    limits.seconds = o->time_limit;
    limits.memory_bytes = static_cast<std::int64_t>(o->memory_limit_mb * 1024.0 * 1024.0);
    storage::run_read_only_query(db, o->sql, *sink, limits);
  });
}

void build_merge_command(CLI::App& merge, const CommandContext& context) {
  std::ostream& out = context.out;
  struct Options {
    std::string out_path;
    std::vector<std::string> shards;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = &merge;
  cmd->add_option("--out", o->out_path, "output database (created if missing)")->required();
  cmd->add_option("shards", o->shards, "shard databases")->required();
  std::ostream& err = context.err;
  int& exit_code = context.exit_code;
  cmd->callback([o, &out, &err, &exit_code] {
    for (const auto& shard : o->shards) storage::check_mergeable_shard(shard);  // before the output is touched
    storage::Database db = storage::open_results_database(o->out_path);
    // SIGINT/SIGTERM roll back the shard being merged and stop: exit 130, the same
    // command finishes the merge.
    const StopSignal stop;
    storage::MergeSummary s;
    try {
      s = storage::merge_databases(db, o->shards, &stop.flag());
    } catch (const storage::MergeInterrupted& e) {
      err << "ctrlsweep: " << e.what() << "; run the same command to finish\n";
      exit_code = kExitInterrupted;
      return;
    }
    out << fmt::format("merged {} database(s) into {}: {} new sweep(s), {} points added, {} already present\n",
                       o->shards.size(), o->out_path, s.sweeps_created, s.points_added, s.points_already_present);
  });
}


}  // namespace ctrlsweep::cli
