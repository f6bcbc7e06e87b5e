#pragma once
// Runs a user's SQL against a results database without any possibility of writing or
// of reaching anything outside the file: the connection is opened read-only, and an
// authorizer admits only reading actions (SELECT, reads of columns, recursive CTEs, the
// read-only PRAGMAs that describe the schema, table-valued functions such as json_each)
// and only the SQL functions of an allow-list (core, date/time, math, JSON, window and
// aggregate functions; nothing that loads code, touches files or trades in pointers).
// Anything else, including ATTACH/DETACH, transactions and writing PRAGMAs, is refused
// with a message naming it. Every statement is checked before the first one runs.

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "storage/database.hpp"

namespace ctrlsweep::storage {

using QueryCell = std::variant<std::monostate, std::int64_t, double, std::string>;

class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;  // once per statement with columns
  virtual void row(const std::vector<QueryCell>& cells) = 0;
  virtual void end() = 0;
};

// Limits a user may set on one query (0: none). Exceeding one stops the query with
// InputError; rows already passed to the sink stay there.
struct QueryLimits {
  double seconds = 0.0;           // wall time of the whole query
  std::int64_t memory_bytes = 0;  // SQLite's heap while the query runs
};

// Every statement in `sql`, in order. Throws InputError for a refused action or invalid
// SQL (with SQLite's message). A BLOB cell arrives as its SQL literal text (X'00FF').
void run_read_only_query(Database& db, std::string_view sql, RowSink& sink, const QueryLimits& limits = {});

// The SQL functions a query may call, sorted (for the documentation and the tests).
std::vector<std::string_view> allowed_query_functions();

}  // namespace ctrlsweep::storage
