#include "io/db/project_database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/util/error.h"
#include "io/db/migrations.h"
#include "io/db/sqlite_handle.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ReadFileBytes;
using testing::TempDir;

// The message of the InputError `body` throws, with its file.
template <typename Body>
std::string InputErrorOf(Body&& body) {
  try {
    body();
  } catch (const InputError& error) {
    return error.where() + ": " + error.what();
  }
  return "(no InputError)";
}

bool HasSideFiles(const fs::path& path) {
  return fs::exists(path.string() + "-wal") || fs::exists(path.string() + "-shm");
}

TEST(ProjectDatabase, CreateThenOpenRoundTrip) {
  TempDir dir;
  const auto path = dir / "p.db";
  ProjectDatabase::Create(path);
  EXPECT_FALSE(HasSideFiles(path));
  auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
  EXPECT_EQ(db.SchemaVersion(), ProjectDatabase::LatestSchemaVersion());
  EXPECT_EQ(sqlite::IntPragma(db.handle(), "application_id"), db::kApplicationId);
  EXPECT_EQ(sqlite::IntPragma(db.handle(), "foreign_keys"), 1);
  sqlite::Statement mode(db.handle(), "PRAGMA journal_mode");
  ASSERT_TRUE(mode.Step());
  EXPECT_EQ(mode.Text(0), "wal");
  const ProjectSummary summary = db.Summary();
  EXPECT_EQ(summary.schema_version, ProjectDatabase::LatestSchemaVersion());
  EXPECT_EQ(summary.recordings, 0);
  EXPECT_EQ(summary.attributes, 6);
  std::vector<std::string> names;
  for (const AttributeRow& attribute : db.Attributes()) names.push_back(attribute.name);
  EXPECT_EQ(names, (std::vector<std::string>{"gender", "long_hair", "long_sleeves", "long_trousers",
                                             "jacket", "random_label"}));
  EXPECT_NE(db.Attributes()[0].description.find("male"), std::string::npos);
}

TEST(ProjectDatabase, MigrationsAreNumberedInOrder) {
  const auto& files = migrations::Files();
  ASSERT_GE(files.size(), 2u);
  EXPECT_EQ(ProjectDatabase::LatestSchemaVersion(), static_cast<int>(files.size()));
  EXPECT_EQ(files[0].name, "0001_initial.sql");
}

TEST(ProjectDatabase, CreateRefusesExistingFileAndMissingFolder) {
  TempDir dir;
  const auto path = dir / "p.db";
  testing::WriteFileBytes(path, "keep me");
  EXPECT_NE(InputErrorOf([&] { ProjectDatabase::Create(path); }).find("already exists"),
            std::string::npos);
  EXPECT_EQ(ReadFileBytes(path), "keep me");
  EXPECT_NE(
      InputErrorOf([&] { ProjectDatabase::Create(dir / "no" / "p.db"); }).find("does not exist"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(ProjectDatabase, MissingFileIsRefusedAndNotCreated) {
  TempDir dir;
  const auto path = dir / "missing.db";
  const std::string message =
      InputErrorOf([&] { ProjectDatabase::Open(path, ProjectDatabase::Access::kRead); });
  EXPECT_NE(message.find(path.string() + ": no such project file"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(HasSideFiles(path));
}

TEST(ProjectDatabase, FileThatIsNotSqliteIsRefusedAndUnchanged) {
  TempDir dir;
  for (const std::string& bytes :
       {std::string("this is a text file\n"), std::string(), std::string("SQLite format 3")}) {
    const auto path = dir / "notes.db";
    testing::WriteFileBytes(path, bytes);
    for (const auto access : {ProjectDatabase::Access::kRead, ProjectDatabase::Access::kWrite}) {
      const std::string message = InputErrorOf([&] { ProjectDatabase::Open(path, access); });
      EXPECT_NE(message.find("not a Tessera project"), std::string::npos) << message;
      EXPECT_EQ(ReadFileBytes(path), bytes);
      EXPECT_FALSE(HasSideFiles(path));
    }
  }
}

TEST(ProjectDatabase, SqliteFileOfAnotherProgramIsRefusedAndUnchanged) {
  TempDir dir;
  const auto path = dir / "other.db";
  sqlite::Exec(sqlite::Open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE).get(),
               "CREATE TABLE t (a); INSERT INTO t VALUES (1);");
  const std::string before = ReadFileBytes(path);
  const std::string message =
      InputErrorOf([&] { ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite); });
  EXPECT_NE(message.find("another program"), std::string::npos) << message;
  EXPECT_EQ(ReadFileBytes(path), before);
}

TEST(ProjectDatabase, DamagedSqliteFileIsRefused) {
  TempDir dir;
  const auto path = dir / "damaged.db";
  ProjectDatabase::Create(path);
  std::string bytes = ReadFileBytes(path);
  for (size_t i = 100; i < bytes.size(); ++i) bytes[i] = '\x5a';
  testing::WriteFileBytes(path, bytes);
  EXPECT_THROW(
      {
        auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kRead);
        db.Summary();
      },
      InputError);
}

TEST(ProjectDatabase, NewerSchemaIsRefusedAndUnchanged) {
  TempDir dir;
  const auto path = dir / "p.db";
  ProjectDatabase::Create(path);
  const int newer = ProjectDatabase::LatestSchemaVersion() + 1;
  testing::RunSql(path, "PRAGMA user_version = " + std::to_string(newer));
  const std::string before = ReadFileBytes(path);
  for (const auto access : {ProjectDatabase::Access::kRead, ProjectDatabase::Access::kWrite}) {
    const std::string message = InputErrorOf([&] { ProjectDatabase::Open(path, access); });
    EXPECT_EQ(message, path.string() + ": written by a newer Tessera (schema " +
                           std::to_string(newer) + "; this build knows up to " +
                           std::to_string(newer - 1) + ")");
  }
  EXPECT_EQ(ReadFileBytes(path), before);
  EXPECT_FALSE(HasSideFiles(path));
}

TEST(ProjectDatabase, OlderSchemaReadsFromAMigratedCopyAndLeavesTheFile) {
  TempDir dir;
  const auto path = dir / "old.db";
  testing::CreateProjectAtVersion(path, 1);
  const std::string before = ReadFileBytes(path);
  {
    auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kRead);
    EXPECT_EQ(db.SchemaVersion(), 1);
    EXPECT_EQ(db.Summary().attributes, 6);
    EXPECT_TRUE(db.VoteHistory("nobody").empty());  // vote_history is a schema 2 table
    EXPECT_THROW(db.AddAnnotator("ann"), std::logic_error);
  }
  EXPECT_EQ(ReadFileBytes(path), before);
  EXPECT_FALSE(HasSideFiles(path));
}

// Shards read a project as an immutable snapshot (docs/scaling.md): no -wal or -shm files, no
// writes, an older schema migrated in memory, and a project with a write-ahead log refused.
TEST(ProjectDatabase, SnapshotReadsWithoutSideFilesAndRefusesAProjectInUse) {
  TempDir dir;
  const auto path = dir / "p #1?.db";  // characters a file: URI must escape
  ProjectDatabase::Create(path);
  ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite).AddAnnotator("ann");
  const std::string before = ReadFileBytes(path);
  {
    auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kSnapshot);
    EXPECT_EQ(db.Summary().annotators, 1);
    EXPECT_FALSE(HasSideFiles(path));
    EXPECT_THROW(db.AddAnnotator("other"), std::logic_error);
  }
  EXPECT_EQ(ReadFileBytes(path), before);
  {
    const auto writer = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
    writer.Summary();
    ASSERT_TRUE(fs::exists(path.string() + "-wal"));  // a reader of a WAL project makes one
    EXPECT_NE(InputErrorOf([&] {
                ProjectDatabase::Open(path, ProjectDatabase::Access::kSnapshot);
              }).find("write-ahead log"),
              std::string::npos);
  }
  const auto old = dir / "old.db";
  testing::CreateProjectAtVersion(old, 1);
  auto db = ProjectDatabase::Open(old, ProjectDatabase::Access::kSnapshot);
  EXPECT_EQ(db.SchemaVersion(), 1);
  EXPECT_TRUE(db.VoteHistory("nobody").empty());
  EXPECT_NE(InputErrorOf([&] {
              ProjectDatabase::Open(dir / "none.db", ProjectDatabase::Access::kSnapshot);
            }).find("no such project file"),
            std::string::npos);
}

TEST(ProjectDatabase, OlderSchemaIsMigratedByTheFirstWrite) {
  TempDir dir;
  const auto path = dir / "old.db";
  testing::CreateProjectAtVersion(path, 1);
  const std::string before = ReadFileBytes(path);
  {
    auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
    EXPECT_EQ(db.SchemaVersion(), 1);
    EXPECT_EQ(db.Summary().schema_version, 1);
    EXPECT_TRUE(db.VoteHistory("nobody").empty());  // read from the migrated snapshot
  }
  EXPECT_EQ(ReadFileBytes(path), before) << "opening for writing must not migrate";
  {
    auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
    db.AddAnnotator("ann");
    EXPECT_EQ(db.Summary().schema_version, ProjectDatabase::LatestSchemaVersion());
    EXPECT_EQ(db.Summary().annotators, 1);
  }
  auto reopened = ProjectDatabase::Open(path, ProjectDatabase::Access::kRead);
  EXPECT_EQ(reopened.SchemaVersion(), ProjectDatabase::LatestSchemaVersion());
  EXPECT_EQ(sqlite::IntPragma(reopened.handle(), "user_version"),
            ProjectDatabase::LatestSchemaVersion());
}

TEST(ProjectDatabase, FailedWriteOnOlderSchemaLeavesTheFileAsItWas) {
  TempDir dir;
  const auto path = dir / "old.db";
  testing::CreateProjectAtVersion(path, 1);
  const std::string before = ReadFileBytes(path);
  {
    auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
    EXPECT_THROW(db.SetVote("nobody", "gender", "ann", VoteValue::kYes), InputError);
  }
  EXPECT_EQ(ReadFileBytes(path), before);
  auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kRead);
  EXPECT_EQ(db.SchemaVersion(), 1);
}

TEST(ProjectDatabase, ReadHandleRefusesWrites) {
  TempDir dir;
  const auto path = dir / "p.db";
  ProjectDatabase::Create(path);
  auto db = ProjectDatabase::Open(path, ProjectDatabase::Access::kRead);
  EXPECT_THROW(db.AddAnnotator("ann"), std::logic_error);
  EXPECT_THROW(
      sqlite::Exec(db.handle(), "INSERT INTO annotators (name, created_at) VALUES ('a', '')"),
      std::exception);
}

TEST(ProjectDatabase, MovedHandleKeepsWorking) {
  TempDir dir;
  const auto path = dir / "p.db";
  ProjectDatabase::Create(path);
  auto first = ProjectDatabase::Open(path, ProjectDatabase::Access::kWrite);
  ProjectDatabase second = std::move(first);
  second.AddAnnotator("ann");
  first = std::move(second);
  EXPECT_EQ(first.Summary().annotators, 1);
}

}  // namespace
}  // namespace tessera
