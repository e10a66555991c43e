#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <optional>

#include "io/db/project_database.h"
#include "tests/io/db/db_test_util.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

constexpr int kWritesPerProcess = 200;

// Each write is its own BEGIN IMMEDIATE transaction; the persons are shared between the two
// processes (one dataset), so both also race to create and reuse the same rows.
VoteValue VoteOf(int write) { return write % 3 == 0 ? VoteValue::kYes : VoteValue::kNo; }
const char* PersonOf(int write) { return write % 2 == 0 ? "shared_a" : "shared_b"; }

// History entries one process leaves: one per change of each of its two votes.
size_t ExpectedHistoryPerProcess() {
  size_t changes = 0;
  std::optional<VoteValue> last[2];
  for (int i = 0; i < kWritesPerProcess; ++i) {
    if (last[i % 2] != VoteOf(i)) ++changes;
    last[i % 2] = VoteOf(i);
  }
  return changes;
}

int WriteRecordings(const std::filesystem::path& project, const std::filesystem::path& folder,
                    int process) {
  try {
    auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite);
    const std::string annotator = "annotator_" + std::to_string(process);
    db.AddAnnotator(annotator);
    for (int i = 0; i < kWritesPerProcess; ++i) {
      const std::string name = std::to_string(process) + "_" + std::to_string(i);
      RecordingImport import;
      import.fingerprint = name;
      db.AddRecording(testing::MakeIndex(folder / name, "lab", 3, {"shared_a", "shared_b"}),
                      import);
      db.SetVote(PersonOf(i), "gender", annotator, VoteOf(i));
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "writer %d: %s\n", process, error.what());
    return 1;
  }
}

TEST(ConcurrentWriters, TwoProcessesWritingAtOnceLoseNothing) {
  testing::TempDir dir;
  const auto project = dir / "shared.db";
  ProjectDatabase::Create(project);
  std::fflush(nullptr);  // the children must not flush the parent's buffers again
  // Both children wait at this pipe until both exist, so a loaded machine cannot run one writer
  // to the end before the other starts.
  int start[2];
  ASSERT_EQ(pipe(start), 0);
  pid_t children[2] = {};
  for (int process = 0; process < 2; ++process) {
    children[process] = fork();
    ASSERT_GE(children[process], 0);
    if (children[process] == 0) {
      close(start[1]);
      char go = 0;
      if (read(start[0], &go, 1) != 1) _exit(3);
      _exit(WriteRecordings(project, dir.path(), process));
    }
  }
  close(start[0]);
  ASSERT_EQ(write(start[1], "gg", 2), 2);
  close(start[1]);
  for (const pid_t child : children) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  }
  auto db = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
  const ProjectSummary summary = db.Summary();
  EXPECT_EQ(summary.recordings, 2 * kWritesPerProcess);
  EXPECT_EQ(summary.frames, 2 * kWritesPerProcess * 3);
  EXPECT_EQ(summary.detections, 2 * kWritesPerProcess * 3 * 2);
  EXPECT_EQ(summary.persons, 2);
  EXPECT_EQ(summary.annotators, 2);
  EXPECT_EQ(summary.votes, 4);
  EXPECT_EQ(db.VoteHistory("shared_a").size() + db.VoteHistory("shared_b").size(),
            2 * ExpectedHistoryPerProcess());
  // The two writers must really have overlapped, or the test proves nothing.
  int turns = 0;
  char last = '\0';
  for (const RecordingRow& recording : db.Recordings()) {
    if (recording.fingerprint[0] != last) ++turns;
    last = recording.fingerprint[0];
  }
  EXPECT_GE(turns, 2);  // at least one hand-over; the barrier makes it near certain
  RecordProperty("writer_turns", turns);
}

}  // namespace
}  // namespace tessera

namespace tessera {
namespace {

// Opening a second connection in a process that holds one must not drop the first's locks: the
// header check used to open and close the file, which releases every POSIX lock of the process
// on it, so another process's connection took itself for the last one when it closed and deleted
// the -wal and -shm files under the first (docs/RELIABILITY.md, Many writers). The process that
// holds the connections is the child: SQLite's state must not cross a fork.
TEST(ConcurrentWriters, ASecondConnectionKeepsTheFirstsLocks) {
  testing::TempDir dir;
  const auto project = dir / "p.db";
  ProjectDatabase::Create(project);
  std::fflush(nullptr);
  int ready[2], go[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(go), 0);
  const pid_t holder = fork();
  ASSERT_GE(holder, 0);
  if (holder == 0) {
    try {
      const auto held = ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);
      held.Attributes();  // read once: in WAL mode the connection now keeps a shared lock
      ProjectDatabase::Open(project, ProjectDatabase::Access::kRead);  // opened and closed
      char byte = 'r';
      if (write(ready[1], &byte, 1) != 1 || read(go[0], &byte, 1) != 1) _exit(2);
      held.Attributes();
      _exit(0);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "holder: %s\n", error.what());
      _exit(1);
    }
  }
  char byte = 0;
  ASSERT_EQ(read(ready[0], &byte, 1), 1);
  ProjectDatabase::Open(project, ProjectDatabase::Access::kWrite).AddAnnotator("other");
  // This connection was not the last: it must have left the write-ahead log in place.
  EXPECT_TRUE(std::filesystem::exists(project.string() + "-wal"));
  EXPECT_TRUE(std::filesystem::exists(project.string() + "-shm"));
  ASSERT_EQ(write(go[1], "g", 1), 1);
  int status = 0;
  ASSERT_EQ(waitpid(holder, &status, 0), holder);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "holder status " << status;
}

}  // namespace
}  // namespace tessera
