#pragma once
// Database and Statement: thin RAII owners of an sqlite3 connection and a prepared
// statement, throwing StorageError with SQLite's message (and the SQL) on failure.
// Both are movable, not copyable; a Database must outlive its statements. One connection
// belongs to one thread at a time.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace ctrlsweep::storage {

class StorageError : public std::runtime_error {
 public:
  explicit StorageError(const std::string& message, int code = 0) : std::runtime_error(message), code_(code) {}
  // SQLite's extended result code (SQLITE_BUSY, SQLITE_NOTADB, ...), 0 when none applies.
  int code() const { return code_; }

 private:
  int code_;
};

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, std::string_view sql);  // prepares exactly one statement
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based. Text is copied by SQLite (safe for temporaries).
  Statement& bind_null(int index);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  // Text that stays alive and unchanged until the statement is reset: SQLite reads it in
  // place instead of copying it.
  Statement& bind_static(int index, std::string_view value);

  bool step();   // true while a row is available; throws on error
  void run();    // step() to completion, then reset()
  void reset();  // ready to run again (bindings kept)

  int columns() const;
  std::string column_name(int column) const;
  bool is_null(int column) const;
  int column_type(int column) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  double column_double(int column) const;
  std::int64_t column_int(int column) const;
  std::string column_text(int column) const;
  bool readonly() const;
  sqlite3_stmt* handle() const { return stmt_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// Every connection is opened by a `file:` URI built from the path (so no character of a
// path is ever read as URI syntax; ":memory:" is the one exception), in SQLite's defensive
// mode (no writes to the schema or shadow tables by SQL), with extension loading and
// fts3_tokenizer() (raw C pointers in and out) disabled.
class Database {
 public:
  // kReadOnlyImmutable: for a file no one writes and whose directory may be read-only
  // (no -shm or -wal is created; SQLite assumes the file does not change while open).
  enum class Mode { kReadWriteCreate, kReadWrite, kReadOnly, kReadOnlyImmutable };
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void execute(std::string_view sql);  // one or more statements, no results
  Statement prepare(std::string_view sql) const { return Statement(db_, sql); }
  std::int64_t scalar_int(std::string_view sql) const;  // first column of the first row
  std::optional<std::string> scalar_text(std::string_view sql) const;

  std::int64_t last_insert_rowid() const;
  int changes() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

// `path` as an SQLite `file:` URI (RFC 3986 percent-encoding of everything but unreserved
// characters and '/'), with `query` ("mode=ro", ...) appended when not empty.
std::string sqlite_file_uri(const std::string& path, std::string_view query = {});

// BEGIN IMMEDIATE on construction; ROLLBACK unless commit() was called.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace ctrlsweep::storage
