#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

// Small RAII wrappers over the SQLite C API, used by the project database only.
namespace tessera::sqlite {

// An SQLite failure that is not the user's fault (user-caused ones, such as a file that is not a
// database or is read-only, are thrown as InputError naming the file).
class Error : public std::runtime_error {
 public:
  Error(int code, const std::string& what) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }  // extended result code

 private:
  int code_;
};

// Throws for `rc` unless it is SQLITE_OK; `context` says what was being done.
void Check(sqlite3* db, int rc, std::string_view context);
[[noreturn]] void Throw(sqlite3* db, int rc, std::string_view context);

struct ConnectionCloser {
  void operator()(sqlite3* db) const noexcept;
};
using Connection = std::unique_ptr<sqlite3, ConnectionCloser>;

// Opens with the given SQLITE_OPEN_* flags, extended result codes on.
Connection Open(const std::filesystem::path& path, int flags);
// An empty in-memory database.
Connection OpenMemory();

// Runs SQL text that may hold several statements and takes no parameters.
void Exec(sqlite3* db, const std::string& sql);
// The integer value of `PRAGMA name`.
int64_t IntPragma(sqlite3* db, std::string_view name);
int64_t LastInsertId(sqlite3* db);
int Changes(sqlite3* db);

// A prepared statement; Bind* take 1-based parameter indexes, column reads 0-based ones.
class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int index, int value);
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);  // NaN binds NULL, as SQLite would store it
  Statement& Bind(int index, std::string_view value);
  Statement& Bind(int index, const std::string& value) {
    return Bind(index, std::string_view(value));
  }
  Statement& Bind(int index, const char* value) { return Bind(index, std::string_view(value)); }
  Statement& Bind(int index, std::nullopt_t);
  Statement& BindBlob(int index, const std::vector<uint8_t>& value);  // empty binds NULL
  template <typename T>
  Statement& Bind(int index, const std::optional<T>& value) {
    return value ? Bind(index, *value) : Bind(index, std::nullopt);
  }

  // Steps once; true when a row is ready to read, false when the statement is done.
  bool Step();
  // Steps to the end (for writes), then resets for the next use.
  void Run();
  // Ready for new bindings and another run.
  void Reset();

  bool IsNull(int column) const;
  int64_t Int(int column) const;
  double Double(int column) const;
  std::string Text(int column) const;
  std::optional<int64_t> OptInt(int column) const;
  std::optional<double> OptDouble(int column) const;
  std::vector<uint8_t> Blob(int column) const;  // empty for NULL

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// `BEGIN IMMEDIATE` on construction, `ROLLBACK` on destruction unless committed. IMMEDIATE takes
// the write lock up front: a deferred transaction that upgrades later fails with
// SQLITE_BUSY_SNAPSHOT, which the busy timeout cannot cure.
class Transaction {
 public:
  explicit Transaction(sqlite3* db);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void Commit();

 private:
  sqlite3* db_;
  bool open_ = true;
};

// A deferred `BEGIN` for reads only: every query until the end sees one snapshot of the file (in
// WAL mode, the commits before its first read), however many writers commit meanwhile. Nested
// use (already inside a transaction) does nothing. Ended on destruction.
class ReadTransaction {
 public:
  explicit ReadTransaction(sqlite3* db);
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;
  ~ReadTransaction();

 private:
  sqlite3* db_;
  bool open_ = false;
};

}  // namespace tessera::sqlite
