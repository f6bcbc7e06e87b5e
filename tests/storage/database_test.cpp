// Database: the connection every results file is opened with. Paths are passed to SQLite
// as encoded URIs (no path character is URI syntax), and the SQL functions that trade in
// raw pointers are disabled.
#include "storage/database.hpp"

#include <filesystem>

#include <gtest/gtest.h>

namespace ctrlsweep::storage {
namespace {

TEST(Database, FileUriEncodesEverythingButUnreservedCharacters) {
  EXPECT_EQ(sqlite_file_uri("results.db"), "file:results.db");
  EXPECT_EQ(sqlite_file_uri("/tmp/a b/x%41#y?.db", "mode=ro"), "file:///tmp/a%20b/x%2541%23y%3F.db?mode=ro");
  // A path starting with "//" must not become a URI authority (host name).
  EXPECT_EQ(sqlite_file_uri("//srv/r.db"), "file:////srv/r.db");
  EXPECT_EQ(sqlite_file_uri("file:x.db"), "file:file%3Ax.db");
}

TEST(Database, PathsWithUriCharactersOpenThatVeryFile) {
  const auto dir = std::filesystem::temp_directory_path() / "ctrlsweep_test_uri";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* name : {"x%41.db", "y#z.db", "q?mode=memory.db", "file:u.db"}) {
    const std::string path = (dir / name).string();
    {
      Database db(path, Database::Mode::kReadWriteCreate);
      db.execute("CREATE TABLE t (x INTEGER)");
    }
    EXPECT_TRUE(std::filesystem::is_regular_file(path)) << name;
  }
  // Exactly the four files: "x%41.db" did not open "xA.db", "y#z.db" not "y".
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 4);
  std::filesystem::remove_all(dir);
}

// A write that fails names the file: "attempt to write a readonly database (in 'BEGIN
// IMMEDIATE')" or "database or disk is full (in 'COMMIT')" alone named none.
TEST(Database, EveryErrorNamesTheFile) {
  const auto dir = std::filesystem::temp_directory_path() / "ctrlsweep_test_error_file";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "results.db").string();
  {
    Database db(path, Database::Mode::kReadWriteCreate);
    db.execute("CREATE TABLE t (x INTEGER)");
  }
  Database reader(path, Database::Mode::kReadOnly);
  const auto message_of = [](auto&& action) {
    try {
      action();
    } catch (const StorageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (const std::string& message :
       {message_of([&] { reader.execute("INSERT INTO t VALUES (1)"); }),
        message_of([&] { Statement s = reader.prepare("INSERT INTO t VALUES (2)"); s.run(); }),
        message_of([&] { (void)reader.prepare("SELECT * FROM no_such_table"); })}) {
    EXPECT_NE(message.find(std::filesystem::canonical(path).string()), std::string::npos) << message;
  }
  std::filesystem::remove_all(dir);
}

TEST(Database, PointerFunctionsAndSchemaWritesAreRefused) {
  Database db(":memory:", Database::Mode::kReadWriteCreate);
  // The one-argument form returned a library address, the two-argument form accepted one
  // (and a crafted one crashed the process on the next full-text match).
  EXPECT_THROW(db.scalar_text("SELECT hex(fts3_tokenizer('simple'))"), StorageError);
  EXPECT_THROW(db.execute("SELECT fts3_tokenizer('simple', x'4141414141414141')"), StorageError);
  EXPECT_THROW(db.execute("SELECT load_extension('/lib/x86_64-linux-gnu/libc.so.6')"), StorageError);
  db.execute("CREATE TABLE t (x INTEGER)");
  // Defensive mode: writable_schema cannot be used to edit sqlite_schema.
  db.execute("PRAGMA writable_schema = ON");
  EXPECT_THROW(db.execute("UPDATE sqlite_schema SET sql = 'CREATE TABLE t (y)' WHERE name = 't'"), StorageError);
}

}  // namespace
}  // namespace ctrlsweep::storage
