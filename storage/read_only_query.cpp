#include "storage/read_only_query.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cstring>

#include <fmt/format.h>

#include "engine/input_error.hpp"

namespace ctrlsweep::storage {
namespace {

// PRAGMAs that describe the schema; their argument names a table or index.
constexpr std::array<std::string_view, 7> kDescribingPragmas = {
    "table_info", "table_xinfo", "table_list", "index_list", "index_info", "index_xinfo", "foreign_key_list"};
// PRAGMAs that read a setting when given no value (and write it when given one).
constexpr std::array<std::string_view, 7> kReadingPragmas = {
    "user_version", "schema_version", "page_count", "database_list", "collation_list", "function_list",
    "compile_options"};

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
    case SQLITE_FUNCTION:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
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

}  // namespace

void run_read_only_query(Database& db, std::string_view sql, RowSink& sink) {
  Refusal refusal;
  sqlite3* handle = db.handle();
  sqlite3_set_authorizer(handle, authorize, &refusal);
  struct Reset {
    sqlite3* h;
    ~Reset() { sqlite3_set_authorizer(h, nullptr, nullptr); }
  } reset{handle};

  std::string text(sql);
  const char* cursor = text.c_str();
  const char* end = cursor + text.size();
  bool any = false;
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
      throw InputError(fmt::format("SQL error: {}", sqlite3_errmsg(handle)));
    }
    cursor = tail;
    if (raw == nullptr) continue;  // whitespace or a comment
    std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> stmt(raw, sqlite3_finalize);
    if (!refusal.reason.empty()) throw InputError(fmt::format("query is read-only: refusing {}", refusal.reason));
    if (!sqlite3_stmt_readonly(raw)) {
      throw InputError(fmt::format("query is read-only: refusing '{}'", sqlite3_sql(raw)));
    }
    any = true;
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
      if (step != SQLITE_ROW) throw InputError(fmt::format("SQL error: {}", sqlite3_errmsg(handle)));
      for (int i = 0; i < n; ++i) {
        switch (sqlite3_column_type(raw, i)) {
          case SQLITE_NULL: cells[i] = std::monostate{}; break;
          case SQLITE_INTEGER: cells[i] = static_cast<std::int64_t>(sqlite3_column_int64(raw, i)); break;
          case SQLITE_FLOAT: cells[i] = sqlite3_column_double(raw, i); break;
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
  if (!any) throw InputError("query: no SQL statement given");
}

}  // namespace ctrlsweep::storage
