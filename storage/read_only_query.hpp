#pragma once
// Runs a user's SQL against a results database without any possibility of writing:
// the connection is opened read-only, and an authorizer admits only reading actions
// (SELECT, reads of columns, functions, recursive CTEs and the read-only PRAGMAs that
// describe the schema). Anything else, including ATTACH/DETACH, transactions and writing
// PRAGMAs, is refused with a message naming the action before the statement runs.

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

// Every statement in `sql`, in order. Throws InputError for a refused action or invalid
// SQL (with SQLite's message).
void run_read_only_query(Database& db, std::string_view sql, RowSink& sink);

}  // namespace ctrlsweep::storage
