#include "storage/read_only_query.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"

namespace ctrlsweep::storage {
namespace {

// PRAGMAs that describe the schema; their argument names a table or index.
constexpr std::array<std::string_view, 7> kDescribingPragmas = {
    "table_info", "table_xinfo", "table_list", "index_list", "index_info", "index_xinfo", "foreign_key_list"};
// PRAGMAs that read a setting when given no value (and write it when given one).
constexpr std::array<std::string_view, 7> kReadingPragmas = {
    "user_version", "schema_version", "page_count", "database_list", "collation_list", "function_list",
    "compile_options"};

// Functions a read-only analysis needs. Deliberately absent: load_extension,
// fts3_tokenizer (pointers), readfile/writefile/edit (shell extensions), sqlite_offset
// and every function SQLite or an extension may add later.
constexpr std::array<std::string_view, 115> kAllowedFunctions = {
    "abs", "acos", "acosh", "asin", "asinh", "atan", "atan2", "atanh", "avg", "ceil", "ceiling", "char",
    "changes", "coalesce", "cos", "cosh", "count", "cume_dist", "date", "datetime", "degrees", "dense_rank", "exp",
    "first_value", "floor", "format", "glob", "group_concat", "hex", "ifnull", "iif", "instr", "json",
    "json_array", "json_array_length", "json_each", "json_extract", "json_group_array", "json_group_object",
    "json_insert", "json_object", "json_patch", "json_quote", "json_remove", "json_replace", "json_set",
    "json_tree", "json_type", "json_valid", "julianday", "lag", "last_value", "lead", "length", "like",
    "likelihood", "likely", "ln", "log", "log10", "log2", "lower", "ltrim", "max", "min", "mod", "nth_value",
    "ntile", "nullif", "percent_rank", "pi", "pow", "power", "printf", "quote", "radians", "random",
    "randomblob", "rank", "replace", "round", "row_number", "rtrim", "sign", "sin", "sinh", "sqlite_version",
    "sqrt", "strftime", "substr", "substring", "sum", "tan", "tanh", "time", "total", "total_changes", "trim",
    "trunc", "typeof", "unicode", "unixepoch", "unlikely", "upper", "zeroblob", "->", "->>", "json_error_position",
    "octet_length", "concat", "concat_ws", "string_agg", "median", "timediff", "unhex"};

template <std::size_t N>
bool listed(const std::array<std::string_view, N>& list, std::string_view name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

struct Refusal {
  std::string reason;
  bool provisional = false;  // a write to sqlite_schema: the CREATE/DROP that causes it says more
};

std::string_view action_name(int action) {
  switch (action) {
    case SQLITE_INSERT: return "INSERT";
    case SQLITE_UPDATE: return "UPDATE";
    case SQLITE_DELETE: return "DELETE";
    case SQLITE_ATTACH: return "ATTACH";
    case SQLITE_DETACH: return "DETACH";
    case SQLITE_TRANSACTION: return "a transaction statement";
    case SQLITE_SAVEPOINT: return "SAVEPOINT";
    case SQLITE_ALTER_TABLE: return "ALTER TABLE";
    case SQLITE_REINDEX: return "REINDEX";
    case SQLITE_ANALYZE: return "ANALYZE";
    case SQLITE_CREATE_VTABLE: case SQLITE_DROP_VTABLE: return "a virtual-table statement";
    case SQLITE_CREATE_INDEX: case SQLITE_CREATE_TABLE: case SQLITE_CREATE_TEMP_INDEX:
    case SQLITE_CREATE_TEMP_TABLE: case SQLITE_CREATE_TEMP_TRIGGER: case SQLITE_CREATE_TEMP_VIEW:
    case SQLITE_CREATE_TRIGGER: case SQLITE_CREATE_VIEW: return "CREATE";
    case SQLITE_DROP_INDEX: case SQLITE_DROP_TABLE: case SQLITE_DROP_TEMP_INDEX:
    case SQLITE_DROP_TEMP_TABLE: case SQLITE_DROP_TEMP_TRIGGER: case SQLITE_DROP_TEMP_VIEW:
    case SQLITE_DROP_TRIGGER: case SQLITE_DROP_VIEW: return "DROP";
    default: return "this statement";
  }
}

int authorize(void* context, int action, const char* arg1, const char* arg2, const char* /*db*/,
              const char* /*trigger*/) {
  auto* refusal = static_cast<Refusal*>(context);
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_FUNCTION: {
      std::string name = arg2 ? arg2 : "";
      std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
      if (listed(kAllowedFunctions, name)) return SQLITE_OK;
      refusal->reason = fmt::format("the function {}() (not on the allow-list of read-only functions)", name);
      refusal->provisional = false;
      return SQLITE_DENY;
    }
    case SQLITE_PRAGMA: {
      const std::string_view name = arg1 ? arg1 : "";
      if (listed(kDescribingPragmas, name) || (arg2 == nullptr && listed(kReadingPragmas, name))) return SQLITE_OK;
      refusal->reason = arg2 ? fmt::format("PRAGMA {} = {} (a pragma that writes)", name, arg2)
                             : fmt::format("PRAGMA {} (only schema-describing pragmas are allowed)", name);
      refusal->provisional = false;
      return SQLITE_DENY;
    }
    default: {
      if (!refusal->reason.empty() && !refusal->provisional) return SQLITE_DENY;
      const bool row_write = action == SQLITE_INSERT || action == SQLITE_UPDATE || action == SQLITE_DELETE;
      refusal->provisional = row_write && arg1 != nullptr && std::string_view(arg1).rfind("sqlite_", 0) == 0;
      refusal->reason = std::string(action_name(action));
      if (arg1 && (row_write || action == SQLITE_ATTACH)) refusal->reason += fmt::format(" ({})", arg1);
      // A write to the schema table comes first in CREATE and DROP: let compilation go on
      // so that the statement itself is named (it is refused after prepare either way).
      return refusal->provisional ? SQLITE_OK : SQLITE_DENY;
    }
  }
}


std::string blob_literal(const void* data, int bytes) {
  std::string out = "X'";
  const auto* p = static_cast<const unsigned char*>(data);
  for (int i = 0; i < bytes; ++i) out += fmt::format("{:02X}", p[i]);
  return out + "'";
}

struct Deadline {
  std::chrono::steady_clock::time_point at;
  bool expired = false;
};

int check_deadline(void* context) {
  auto* deadline = static_cast<Deadline*>(context);
  deadline->expired = std::chrono::steady_clock::now() > deadline->at;
  return deadline->expired ? 1 : 0;
}

}  // namespace

std::vector<std::string_view> allowed_query_functions() {
  std::vector<std::string_view> names(kAllowedFunctions.begin(), kAllowedFunctions.end());
  std::sort(names.begin(), names.end());
  return names;
}

void run_read_only_query(Database& db, std::string_view sql, RowSink& sink, const QueryLimits& limits) {
  Refusal refusal;
  sqlite3* handle = db.handle();
  sqlite3_set_authorizer(handle, authorize, &refusal);
  Deadline deadline;
  if (limits.seconds > 0) {
    deadline.at = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(limits.seconds));
    sqlite3_progress_handler(handle, 10000, check_deadline, &deadline);
  }
  const sqlite3_int64 previous_heap_limit = sqlite3_hard_heap_limit64(-1);
  if (limits.memory_bytes > 0) sqlite3_hard_heap_limit64(limits.memory_bytes);
  struct Reset {
    sqlite3* h;
    sqlite3_int64 heap_limit;
    ~Reset() {
      sqlite3_set_authorizer(h, nullptr, nullptr);
      sqlite3_progress_handler(h, 0, nullptr, nullptr);
      sqlite3_hard_heap_limit64(heap_limit);
    }
  } reset{handle, previous_heap_limit};
  const auto sql_error = [&] {
    if (deadline.expired) return InputError(fmt::format("query stopped: longer than the time limit of {} s", limits.seconds));
    const int code = sqlite3_errcode(handle);
    if (code == SQLITE_NOMEM && limits.memory_bytes > 0) {
      return InputError(fmt::format("query stopped: it needs more than the memory limit of {} bytes", limits.memory_bytes));
    }
    // Near a column whose name is an SQL keyword (a transient sweep's `order`), say how to
    // name it: "near "order": syntax error" alone does not.
    const std::string message = sqlite3_errmsg(handle);
    for (const char* keyword : {"order", "group", "index", "default", "values"}) {
      if (message == fmt::format("near \"{}\": syntax error", keyword)) {
        return InputError(fmt::format("SQL error: {} ({} is an SQL keyword: to name the column, quote it as \"{}\")",
                                      message, keyword, keyword));
      }
    }
    return InputError(fmt::format("SQL error: {}", message));
  };

  // Every statement is prepared, and so checked, before the first one runs.
  using StatementHandle = std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)>;
  std::vector<StatementHandle> statements;
  std::string text(sql);
  const char* cursor = text.c_str();
  const char* end = cursor + text.size();
  while (cursor < end) {
    sqlite3_stmt* raw = nullptr;
    const char* tail = nullptr;
    refusal.reason.clear();
    refusal.provisional = false;
    const int rc = sqlite3_prepare_v2(handle, cursor, static_cast<int>(end - cursor), &raw, &tail);
    if (rc != SQLITE_OK) {
      if (!refusal.reason.empty()) {
        throw InputError(fmt::format("query is read-only: refusing {}", refusal.reason));
      }
      throw sql_error();
    }
    cursor = tail;
    if (raw == nullptr) continue;  // whitespace or a comment
    StatementHandle stmt(raw, sqlite3_finalize);
    // A provisional refusal (a write to sqlite_schema) of a statement SQLite itself finds
    // read-only was its own bookkeeping (e.g. a table-valued function's first use).
    const bool readonly = sqlite3_stmt_readonly(raw) != 0;
    if (!refusal.reason.empty() && !(refusal.provisional && readonly)) {
      throw InputError(fmt::format("query is read-only: refusing {}", refusal.reason));
    }
    if (!readonly) throw InputError(fmt::format("query is read-only: refusing '{}'", sqlite3_sql(raw)));
    statements.push_back(std::move(stmt));
  }
  if (statements.empty()) throw InputError("query: no SQL statement given");

  for (const StatementHandle& stmt : statements) {
    sqlite3_stmt* raw = stmt.get();
    const int n = sqlite3_column_count(raw);
    if (n > 0) {
      std::vector<std::string> columns;
      for (int i = 0; i < n; ++i) columns.emplace_back(sqlite3_column_name(raw, i));
      sink.begin(columns);
    }
    std::vector<QueryCell> cells(static_cast<std::size_t>(n));
    for (;;) {
      const int step = sqlite3_step(raw);
      if (step == SQLITE_DONE) break;
      if (step != SQLITE_ROW) throw sql_error();
      for (int i = 0; i < n; ++i) {
        switch (sqlite3_column_type(raw, i)) {
          case SQLITE_NULL: cells[i] = std::monostate{}; break;
          case SQLITE_INTEGER: cells[i] = static_cast<std::int64_t>(sqlite3_column_int64(raw, i)); break;
          case SQLITE_FLOAT: cells[i] = sqlite3_column_double(raw, i); break;
          case SQLITE_BLOB: cells[i] = blob_literal(sqlite3_column_blob(raw, i), sqlite3_column_bytes(raw, i)); break;
          default: {
            const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(raw, i));
            cells[i] = std::string(t ? t : "", static_cast<std::size_t>(sqlite3_column_bytes(raw, i)));
          }
        }
      }
      sink.row(cells);
    }
    if (n > 0) sink.end();
  }
}

}  // namespace ctrlsweep::storage
