#include "storage/database.hpp"

#include <sqlite3.h>

#include <cctype>

#include <fmt/format.h>

namespace ctrlsweep::storage {
namespace {

// The file a connection is on, for messages: a full disk or a read-only folder is an
// error about that file ("database or disk is full" alone names none).
std::string file_of(sqlite3* db) {
  const char* name = db ? sqlite3_db_filename(db, "main") : nullptr;
  return name && *name ? std::string(name) : std::string(":memory:");
}

[[noreturn]] void fail(sqlite3* db, std::string_view what) {
  throw StorageError(fmt::format("SQLite, {}: {}: {}", file_of(db), what, db ? sqlite3_errmsg(db) : "out of memory"),
                     db ? sqlite3_extended_errcode(db) : SQLITE_NOMEM);
}

// SQLITE_TRANSIENT without the old-style cast of its macro definition.
const sqlite3_destructor_type kTransient = reinterpret_cast<sqlite3_destructor_type>(static_cast<std::intptr_t>(-1));

void refuse_function(sqlite3_context* context, int /*argc*/, sqlite3_value** /*argv*/) {
  sqlite3_result_error(context, "this function is disabled in ctrlsweep", -1);
}

}  // namespace

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, &tail) != SQLITE_OK) {
    fail(db, fmt::format("preparing '{}'", sql.substr(0, 200)));
  }
  if (stmt_ == nullptr) throw StorageError(fmt::format("SQLite: no statement in '{}'", sql.substr(0, 200)));
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) { other.stmt_ = nullptr; }

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = other.stmt_;
    other.stmt_ = nullptr;
  }
  return *this;
}

Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) fail(db_, "bind");
  return *this;
}

Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) fail(db_, "bind");
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail(db_, "bind");
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), kTransient) != SQLITE_OK) {
    fail(db_, "bind");
  }
  return *this;
}

Statement& Statement::bind_static(int index, std::string_view value) {
  if (sqlite3_bind_text(stmt_, index, value.data(), static_cast<int>(value.size()), SQLITE_STATIC) != SQLITE_OK) {
    fail(db_, "bind");
  }
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const std::string message = fmt::format("SQLite, {}: {} (in '{}')", file_of(db_), sqlite3_errmsg(db_),
                                          std::string_view(sqlite3_sql(stmt_)).substr(0, 200));
  const int code = sqlite3_extended_errcode(db_);
  sqlite3_reset(stmt_);
  throw StorageError(message, code);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() { sqlite3_reset(stmt_); }

int Statement::columns() const { return sqlite3_column_count(stmt_); }
std::string Statement::column_name(int column) const { return sqlite3_column_name(stmt_, column); }
bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
int Statement::column_type(int column) const { return sqlite3_column_type(stmt_, column); }
double Statement::column_double(int column) const { return sqlite3_column_double(stmt_, column); }
std::int64_t Statement::column_int(int column) const { return sqlite3_column_int64(stmt_, column); }
std::string Statement::column_text(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)))
              : std::string();
}
bool Statement::readonly() const { return sqlite3_stmt_readonly(stmt_) != 0; }

std::string sqlite_file_uri(const std::string& path, std::string_view query) {
  // An absolute path gets an empty authority ("file:///..."), so that a path starting
  // with "//" is not read as a host name.
  std::string uri = !path.empty() && path[0] == '/' ? "file://" : "file:";
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalnum(byte) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      uri += c;
    } else {
      uri += fmt::format("%{:02X}", byte);
    }
  }
  if (!query.empty()) uri += fmt::format("?{}", query);
  return uri;
}

Database::Database(const std::string& path, Mode mode) : path_(path) {
  int flags = SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI;
  std::string_view query;
  switch (mode) {
    case Mode::kReadWriteCreate: flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE; break;
    case Mode::kReadWrite: flags |= SQLITE_OPEN_READWRITE; break;
    case Mode::kReadOnly: flags |= SQLITE_OPEN_READONLY; break;
    case Mode::kReadOnlyImmutable:
      flags |= SQLITE_OPEN_READONLY;
      query = "immutable=1";
      break;
  }
  const std::string uri = path == ":memory:" ? path : sqlite_file_uri(path, query);
  if (sqlite3_open_v2(uri.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = fmt::format("cannot open database '{}': {}", path,
                                            db_ ? sqlite3_errmsg(db_) : "out of memory");
    const int code = db_ ? sqlite3_extended_errcode(db_) : SQLITE_NOMEM;
    sqlite3_close(db_);
    db_ = nullptr;
    throw StorageError(message, code);
  }
  sqlite3_extended_result_codes(db_, 1);
  // A file may come from anyone: SQL cannot write the schema or shadow tables, load an
  // extension, or reach fts3_tokenizer(), which hands out and accepts raw C pointers.
  // (The schema itself is verified to be ctrlsweep's before a file is used: schema.hpp.)
  sqlite3_db_config(db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db_, SQLITE_DBCONFIG_ENABLE_FTS3_TOKENIZER, 0, nullptr);
  for (const int arguments : {1, 2}) {
    sqlite3_create_function(db_, "fts3_tokenizer", arguments, SQLITE_UTF8, nullptr, refuse_function, nullptr,
                            nullptr);
  }
  sqlite3_busy_timeout(db_, 30000);
}

Database::~Database() { sqlite3_close(db_); }

Database::Database(Database&& other) noexcept : db_(other.db_), path_(std::move(other.path_)) { other.db_ = nullptr; }

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = other.db_;
    path_ = std::move(other.path_);
    other.db_ = nullptr;
  }
  return *this;
}

void Database::execute(std::string_view sql) {
  const std::string text(sql);
  char* error = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = fmt::format("SQLite, {}: {} (in '{}')", file_of(db_), error ? error : sqlite3_errmsg(db_),
                                            sql.substr(0, 200));
    sqlite3_free(error);
    throw StorageError(message, sqlite3_extended_errcode(db_));
  }
}

std::int64_t Database::scalar_int(std::string_view sql) const {
  Statement s = prepare(sql);
  return s.step() ? s.column_int(0) : 0;
}

std::optional<std::string> Database::scalar_text(std::string_view sql) const {
  Statement s = prepare(sql);
  if (!s.step() || s.is_null(0)) return std::nullopt;
  return s.column_text(0);
}

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Database::changes() const { return sqlite3_changes(db_); }

Transaction::Transaction(Database& db) : db_(db) { db_.execute("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (open_) {
    try {
      db_.execute("ROLLBACK");
    } catch (...) {  // a failed rollback leaves SQLite to roll back on close
    }
  }
}

void Transaction::commit() {
  db_.execute("COMMIT");
  open_ = false;
}

}  // namespace ctrlsweep::storage
