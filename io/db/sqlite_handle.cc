#include "io/db/sqlite_handle.h"

#include <sqlite3.h>

#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace tessera::sqlite {
namespace {

// Codes that mean the file itself is wrong, not the user's to write, or on a full disk: the user
// can fix those.
bool IsUserCaused(int rc) {
  switch (rc & 0xff) {
    case SQLITE_FULL:
    case SQLITE_IOERR:
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
      return true;
    default:
      return false;
  }
}

int ToInt(size_t size) {
  if (size > static_cast<size_t>(std::numeric_limits<int>::max())) {
    throw std::length_error("SQL value too long");
  }
  return static_cast<int>(size);
}

}  // namespace

void Throw(sqlite3* db, int rc, std::string_view context) {
  std::string what(context);
  what += ": ";
  what += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if ((rc & 0xff) == SQLITE_BUSY) what += " (another program holds the project for too long)";
  // A write-ahead log or its index that cannot grow shows as an I/O error, not as SQLITE_FULL.
  if ((rc & 0xff) == SQLITE_IOERR) what += " (is the disk full?)";
  const char* file = db != nullptr ? sqlite3_db_filename(db, "main") : nullptr;
  if (IsUserCaused(rc) && file != nullptr && *file != '\0')
    throw InputError(std::string(file), what);
  throw Error(rc, what);
}

void Check(sqlite3* db, int rc, std::string_view context) {
  if (rc != SQLITE_OK) Throw(db, rc, context);
}

void ConnectionCloser::operator()(sqlite3* db) const noexcept {
  // close_v2 defers the close until unfinalized statements go, instead of leaking the handle.
  sqlite3_close_v2(db);
}

Connection Open(const std::filesystem::path& path, int flags) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Connection db(raw);
  if (rc != SQLITE_OK) {
    const std::string what = raw != nullptr ? sqlite3_errmsg(raw) : sqlite3_errstr(rc);
    if (IsUserCaused(rc)) throw InputError(path, "cannot open: " + what);
    throw Error(rc, path.string() + ": cannot open: " + what);
  }
  sqlite3_extended_result_codes(raw, 1);
  return db;
}

Connection OpenMemory() {
  return Open(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_MEMORY);
}

void Exec(sqlite3* db, const std::string& sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  sqlite3_free(message);  // the same text as sqlite3_errmsg, which Throw adds
  if (rc != SQLITE_OK) Throw(db, rc, "running SQL");
}

int64_t IntPragma(sqlite3* db, std::string_view name) {
  Statement pragma(db, "PRAGMA " + std::string(name));
  if (!pragma.Step()) throw Error(SQLITE_ERROR, "PRAGMA " + std::string(name) + " gave no value");
  return pragma.Int(0);
}

int64_t LastInsertId(sqlite3* db) { return sqlite3_last_insert_rowid(db); }

int Changes(sqlite3* db) { return sqlite3_changes(db); }

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db) {
  const int rc = sqlite3_prepare_v3(db, sql.data(), ToInt(sql.size()), SQLITE_PREPARE_PERSISTENT,
                                    &stmt_, nullptr);
  if (rc != SQLITE_OK) Throw(db, rc, "preparing SQL");
}

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) {
  other.stmt_ = nullptr;
}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = other.stmt_;
    other.stmt_ = nullptr;
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::Bind(int index, int value) {
  Check(db_, sqlite3_bind_int(stmt_, index, value), "binding a parameter");
  return *this;
}

Statement& Statement::Bind(int index, int64_t value) {
  Check(db_, sqlite3_bind_int64(stmt_, index, value), "binding a parameter");
  return *this;
}

Statement& Statement::Bind(int index, double value) {
  if (std::isnan(value)) return Bind(index, std::nullopt);
  Check(db_, sqlite3_bind_double(stmt_, index, value), "binding a parameter");
  return *this;
}

Statement& Statement::Bind(int index, std::string_view value) {
  Check(db_, sqlite3_bind_text(stmt_, index, value.data(), ToInt(value.size()), SQLITE_TRANSIENT),
        "binding a parameter");
  return *this;
}

Statement& Statement::BindBlob(int index, const std::vector<uint8_t>& value) {
  if (value.empty()) return Bind(index, std::nullopt);
  Check(db_, sqlite3_bind_blob(stmt_, index, value.data(), ToInt(value.size()), SQLITE_TRANSIENT),
        "binding a parameter");
  return *this;
}

Statement& Statement::Bind(int index, std::nullopt_t) {
  Check(db_, sqlite3_bind_null(stmt_, index), "binding a parameter");
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  Throw(db_, rc, "running SQL");
}

void Statement::Run() {
  while (Step()) {
  }
  Reset();
}

void Statement::Reset() {
  // The step's error was already thrown by Step(); reset repeats it, so its code is not checked.
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::IsNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

int64_t Statement::Int(int column) const { return sqlite3_column_int64(stmt_, column); }

double Statement::Double(int column) const { return sqlite3_column_double(stmt_, column); }

std::string Statement::Text(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  if (text == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(text),
                     static_cast<size_t>(sqlite3_column_bytes(stmt_, column)));
}

std::vector<uint8_t> Statement::Blob(int column) const {
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  if (data == nullptr) return {};
  return std::vector<uint8_t>(data, data + sqlite3_column_bytes(stmt_, column));
}

std::optional<int64_t> Statement::OptInt(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Int(column);
}

std::optional<double> Statement::OptDouble(int column) const {
  if (IsNull(column)) return std::nullopt;
  return Double(column);
}

Transaction::Transaction(sqlite3* db) : db_(db) { Exec(db, "BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  // Some errors (SQLITE_FULL, IOERR, BUSY, NOMEM) roll back on their own; then there is nothing
  // left to undo.
  if (open_ && sqlite3_get_autocommit(db_) == 0)
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  Exec(db_, "COMMIT");
  open_ = false;
}

ReadTransaction::ReadTransaction(sqlite3* db) : db_(db) {
  if (sqlite3_get_autocommit(db_) == 0) return;
  Exec(db_, "BEGIN");
  open_ = true;
}

ReadTransaction::~ReadTransaction() {
  if (open_ && sqlite3_get_autocommit(db_) == 0)
    sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
}

}  // namespace tessera::sqlite
