#include "io/db/project_database.h"

#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include <array>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "core/util/error.h"
#include "io/db/migrations.h"
#include "io/db/sqlite_handle.h"

namespace tessera {
namespace fs = std::filesystem;
namespace {

constexpr int kBusyTimeoutMs = 10'000;
constexpr int kFastPolls = 100;  // 1 ms apart, then every kSlowPollMs
constexpr int kSlowPollMs = 5;
constexpr std::string_view kSqliteHeader{"SQLite format 3\0", 16};

// Checked before SQLite sees the file: sqlite3_open_v2 on a file that is not a database would
// leave -wal/-shm files beside it, and an empty file would silently become an empty database.
void CheckIsSqliteFile(const fs::path& path) {
  std::error_code error;
  const auto status = fs::status(path, error);
  if (!fs::exists(status)) {
    throw InputError(path, "no such project file (create one with `tessera init`)");
  }
  if (fs::is_directory(status)) throw InputError(path, "is a folder, not a project file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the project file");
  std::array<char, kSqliteHeader.size()> header{};
  in.read(header.data(), header.size());
  if (in.gcount() != static_cast<std::streamsize>(header.size()) ||
      std::string_view(header.data(), header.size()) != kSqliteHeader) {
    throw InputError(path, "not a Tessera project (not an SQLite database)");
  }
}

// Closing any descriptor of a file drops every POSIX lock the process holds on it, SQLite's
// included; SQLite then takes this process's connections for gone, and a writer elsewhere that
// closes may checkpoint and delete the -wal and -shm files under them, which then read "database
// disk image is malformed" (found with the Studio open among many writers: its session stays
// open while each vote opens and closes a second connection; docs/RELIABILITY.md, Many writers).
// So the header check, which opens and closes the file, runs only while this process has no
// connection to the file: one that is open has shown it to be a database already.
class ConnectionsOfThisProcess {
 public:
  // Counts a connection about to be opened on `id`, checking the header first when it is the
  // only one.
  void Add(const ProjectDatabase::FileId& id, const fs::path& path) {
    const std::lock_guard lock(mutex_);
    if (count_[id] == 0) CheckIsSqliteFile(path);
    ++count_[id];
  }
  void Remove(const ProjectDatabase::FileId& id) {
    const std::lock_guard lock(mutex_);
    if (--count_[id] == 0) count_.erase(id);
  }

 private:
  std::mutex mutex_;
  std::map<ProjectDatabase::FileId, int> count_;
};

ConnectionsOfThisProcess& Connections() {
  static ConnectionsOfThisProcess connections;
  return connections;
}

// The file's device and inode (two names of one file are one file); {0, 0} when it cannot be
// looked up, which CheckIsSqliteFile then reports.
ProjectDatabase::FileId IdOf(const fs::path& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return {0, 0};
  return {static_cast<uint64_t>(info.st_dev), static_cast<uint64_t>(info.st_ino)};
}

// A busy timeout that polls often. SQLite's own backs off to 100 ms between tries, so a writer
// waiting on a job that commits many short transactions misses the gaps between them and can
// time out although the project was free again and again.
int WaitWhileBusy(void* /*unused*/, int tries) {
  if (tries >= kFastPolls + (kBusyTimeoutMs - kFastPolls) / kSlowPollMs) return 0;
  sqlite3_sleep(tries < kFastPolls ? 1 : kSlowPollMs);
  return 1;
}

void Configure(sqlite3* db) {
  sqlite::Check(db, sqlite3_busy_handler(db, WaitWhileBusy, nullptr), "setting the busy timeout");
  sqlite::Exec(db, "PRAGMA foreign_keys = ON");
}

std::string NewerSchemaMessage(int64_t version) {
  return "written by a newer Tessera (schema " + std::to_string(version) +
         "; this build knows up to " + std::to_string(db::LatestSchemaVersion()) + ")";
}

// The file's schema version, after checking it is a Tessera project this build can read.
int CheckTesseraSchema(sqlite3* db, const fs::path& path) {
  int64_t application_id = 0;
  int64_t version = 0;
  try {
    application_id = sqlite::IntPragma(db, "application_id");
    version = sqlite::IntPragma(db, "user_version");
  } catch (const InputError& error) {
    // A full or failing disk is not the file's fault: said as it is.
    const int code = sqlite3_errcode(db) & 0xff;
    if (code == SQLITE_IOERR || code == SQLITE_FULL) throw;
    throw InputError(path, std::string("not a Tessera project (") + error.what() + ")");
  }
  if (application_id != db::kApplicationId) {
    throw InputError(path, "not a Tessera project (an SQLite database of another program)");
  }
  if (version > db::LatestSchemaVersion()) throw InputError(path, NewerSchemaMessage(version));
  if (version < 1) throw InputError(path, "not a Tessera project (it has no schema)");
  return static_cast<int>(version);
}

// Setting the journal mode is a write, so it waits for the first write (a command that fails
// before writing leaves the file as it was). Projects are created in WAL mode; this repairs one
// that another tool switched back. It cannot run inside a transaction.
void EnsureWal(sqlite3* db) {
  sqlite::Statement mode(db, "PRAGMA journal_mode");
  if (mode.Step() && mode.Text(0) == "wal") return;
  sqlite::Exec(db, "PRAGMA journal_mode = WAL");
}

// An in-memory copy of the file at the latest schema, so an older project can be read without
// migrating (writing) the file.
sqlite::Connection MigratedCopy(sqlite3* file, int version) {
  auto copy = sqlite::OpenMemory();
  // A memory database can only receive a backup of its own page size.
  sqlite::Exec(copy.get(),
               "PRAGMA page_size = " + std::to_string(sqlite::IntPragma(file, "page_size")));
  sqlite3_backup* backup = sqlite3_backup_init(copy.get(), "main", file, "main");
  if (backup == nullptr) {
    sqlite::Throw(copy.get(), sqlite3_errcode(copy.get()), "copying the project into memory");
  }
  const int rc = sqlite3_backup_step(backup, -1);
  sqlite3_backup_finish(backup);
  if (rc != SQLITE_DONE) sqlite::Throw(copy.get(), rc, "copying the project into memory");
  Configure(copy.get());
  sqlite::Transaction transaction(copy.get());
  db::ApplyMigrations(copy.get(), version, db::LatestSchemaVersion());
  transaction.Commit();
  return copy;
}

bool OnReadOnlyFilesystem(const fs::path& path) {
  struct statvfs info {};
  return ::statvfs(path.c_str(), &info) == 0 && (info.f_flag & ST_RDONLY) != 0;
}

void RemoveDatabaseFiles(const fs::path& path) noexcept {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    fs::remove(fs::path(path.string() + suffix), ignored);
  }
}

}  // namespace

const char* ToString(VoteValue value) {
  switch (value) {
    case VoteValue::kYes:
      return "yes";
    case VoteValue::kNo:
      return "no";
    case VoteValue::kUnsure:
      return "unsure";
  }
  return "unknown";
}

const char* ToString(DetectionReview review) {
  return review == DetectionReview::kAccepted ? "accepted" : "rejected";
}

DetectionReview ParseDetectionReview(const std::string& text) {
  if (text == "accept" || text == "accepted") return DetectionReview::kAccepted;
  if (text == "reject" || text == "rejected") return DetectionReview::kRejected;
  throw InputError("--review", "'" + text + "' is not a review (accept, reject)");
}

int ProjectDatabase::LatestSchemaVersion() { return db::LatestSchemaVersion(); }

void ProjectDatabase::Create(const fs::path& path) {
  std::error_code error;
  if (fs::exists(fs::symlink_status(path, error))) {
    throw InputError(path, "already exists; choose another name or remove it first");
  }
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(folder, error)) {
    throw InputError(path, "the folder " + folder.string() + " does not exist");
  }
  try {
    auto db = sqlite::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    Configure(db.get());
    sqlite::Exec(db.get(), "PRAGMA journal_mode = WAL");
    sqlite::Transaction transaction(db.get());
    sqlite::Exec(db.get(), "PRAGMA application_id = " + std::to_string(db::kApplicationId));
    db::ApplyMigrations(db.get(), 0, db::LatestSchemaVersion());
    transaction.Commit();
  } catch (...) {
    // Never leave a half-created file that looks like a project.
    RemoveDatabaseFiles(path);
    throw;
  }
}

ProjectDatabase ProjectDatabase::Open(const fs::path& path, Access access) {
  const FileId id = IdOf(path);
  Connections().Add(id, path);
  try {
    return OpenCounted(path, access, id);
  } catch (...) {
    Connections().Remove(id);
    throw;
  }
}

namespace {

// file: URI of a path, with what a URI gives a meaning to escaped.
std::string FileUri(const fs::path& path) {
  static const char* kDigits = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const char text : fs::absolute(path).lexically_normal().string()) {
    const auto c = static_cast<unsigned char>(text);
    if (c == '%' || c == '?' || c == '#' || c <= ' ' || c >= 0x7f) {
      uri += '%';
      uri += kDigits[c >> 4];
      uri += kDigits[c & 15];
    } else {
      uri += text;
    }
  }
  return uri + "?immutable=1";
}

sqlite::Connection OpenImmutable(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) throw InputError(path, "no such project file");
  fs::path wal = path;
  wal += "-wal";
  if (fs::exists(wal, error)) {
    throw InputError(path,
                     "has a write-ahead log beside it (a program has it open): close it "
                     "before shards read the project");
  }
  return sqlite::Open(FileUri(path), SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
}

}  // namespace

ProjectDatabase ProjectDatabase::OpenCounted(const fs::path& path, Access access, FileId id) {
  if (access == Access::kSnapshot) {
    auto file = OpenImmutable(path);
    Configure(file.get());
    const int version = CheckTesseraSchema(file.get(), path);
    sqlite::Connection snapshot;
    if (version < db::LatestSchemaVersion()) snapshot = MigratedCopy(file.get(), version);
    if (snapshot) file = std::move(snapshot);
    sqlite::Exec(file.get(), "PRAGMA query_only = ON");
    return ProjectDatabase(path, file.release(), nullptr, version, access, id);
  }
  // A project in WAL mode is not even readable without its -shm file, which a read-only
  // filesystem cannot hold; SQLite would only say it cannot open the file.
  if (OnReadOnlyFilesystem(path)) {
    throw InputError(path, "is on a read-only filesystem; copy the project somewhere writable");
  }
  // Read handles open read-write too (but query_only): a read-only connection cannot remove the
  // -wal/-shm files when it closes. SQLite falls back to read-only for a write-protected file.
  auto file = sqlite::Open(path, SQLITE_OPEN_READWRITE);
  Configure(file.get());
  const int version = CheckTesseraSchema(file.get(), path);
  if (access == Access::kWrite) {
    if (sqlite3_db_readonly(file.get(), "main") == 1) {
      throw InputError(path, "the project file is read-only");
    }
  } else {
    sqlite::Exec(file.get(), "PRAGMA query_only = ON");
  }
  sqlite::Connection snapshot;
  if (version < db::LatestSchemaVersion()) snapshot = MigratedCopy(file.get(), version);
  if (access == Access::kRead && snapshot) {
    sqlite::Exec(snapshot.get(), "PRAGMA query_only = ON");
    file = std::move(snapshot);
  }
  return ProjectDatabase(path, file.release(), snapshot.release(), version, access, id);
}

ProjectDatabase::ProjectDatabase(fs::path path, sqlite3* db, sqlite3* snapshot, int version,
                                 Access access, FileId id)
    : path_(std::move(path)),
      db_(db),
      snapshot_(snapshot),
      version_(version),
      access_(access),
      id_(id),
      counted_(true) {}

ProjectDatabase::ProjectDatabase(ProjectDatabase&& other) noexcept
    : path_(std::move(other.path_)),
      db_(std::exchange(other.db_, nullptr)),
      snapshot_(std::exchange(other.snapshot_, nullptr)),
      version_(other.version_),
      migrated_(other.migrated_),
      access_(other.access_),
      id_(other.id_),
      counted_(std::exchange(other.counted_, false)) {}

ProjectDatabase& ProjectDatabase::operator=(ProjectDatabase&& other) noexcept {
  if (this != &other) {
    Close();
    path_ = std::move(other.path_);
    db_ = std::exchange(other.db_, nullptr);
    snapshot_ = std::exchange(other.snapshot_, nullptr);
    version_ = other.version_;
    migrated_ = other.migrated_;
    access_ = other.access_;
    id_ = other.id_;
    counted_ = std::exchange(other.counted_, false);
  }
  return *this;
}

ProjectDatabase::~ProjectDatabase() { Close(); }

void ProjectDatabase::Close() noexcept {
  sqlite::ConnectionCloser close;
  if (snapshot_ != nullptr) close(std::exchange(snapshot_, nullptr));
  if (db_ != nullptr) close(std::exchange(db_, nullptr));
  if (std::exchange(counted_, false)) Connections().Remove(id_);
}

int ProjectDatabase::SchemaVersion() const { return version_; }

void ProjectDatabase::Write(const std::function<void()>& body) {
  if (access_ != Access::kWrite) {
    throw std::logic_error(path_.string() + ": a write on a project opened for reading");
  }
  EnsureWal(db_);
  sqlite::Transaction transaction(db_);
  // Read inside the transaction: another process may have migrated the file since Open.
  const int64_t current = sqlite::IntPragma(db_, "user_version");
  if (current > db::LatestSchemaVersion()) throw InputError(path_, NewerSchemaMessage(current));
  if (current < db::LatestSchemaVersion()) {
    db::ApplyMigrations(db_, static_cast<int>(current), db::LatestSchemaVersion());
  }
  body();
  transaction.Commit();
  migrated_ = true;
  if (snapshot_ != nullptr) sqlite::ConnectionCloser()(std::exchange(snapshot_, nullptr));
}

void ProjectDatabase::ReadSnapshot(const std::function<void()>& body) const {
  const sqlite::ReadTransaction snapshot(reader());
  body();
}

int64_t ProjectDatabase::DataVersion() const { return sqlite::IntPragma(db_, "data_version"); }

ProjectSummary ProjectDatabase::Summary() const {
  sqlite::Statement counts(reader(), R"sql(
    SELECT (SELECT count(*) FROM recordings), (SELECT count(*) FROM frames),
           (SELECT count(*) FROM persons), (SELECT count(*) FROM subjects),
           (SELECT count(*) FROM tracks), (SELECT count(*) FROM detections),
           (SELECT count(*) FROM hands), (SELECT count(*) FROM annotators),
           (SELECT count(*) FROM attributes), (SELECT count(*) FROM votes),
           (SELECT count(*) FROM reference_labels))sql");
  counts.Step();
  ProjectSummary summary;
  summary.schema_version = migrated_ ? db::LatestSchemaVersion() : version_;
  int column = 0;
  for (int64_t* count : {&summary.recordings, &summary.frames, &summary.persons, &summary.subjects,
                         &summary.tracks, &summary.detections, &summary.hands, &summary.annotators,
                         &summary.attributes, &summary.votes, &summary.reference_labels}) {
    *count = counts.Int(column++);
  }
  return summary;
}

}  // namespace tessera
