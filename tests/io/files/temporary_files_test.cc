#include "io/files/temporary_files.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "io/files/output_file.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

std::string Host() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

// The pid of a process that has ended, as a killed writer's is.
pid_t EndedPid() {
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  return child;
}

// A killed writer whose parent has not reaped it yet: a zombie, which is no writer.
TEST(TemporaryFiles, AZombieWriterHasEnded) {
  testing::TempDir dir;
  const pid_t child = fork();
  if (child == 0) _exit(0);
  // Wait until it has exited, without reaping it.
  siginfo_t info{};
  ASSERT_EQ(waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOWAIT), 0);
  const fs::path left =
      dir / (".m.json.partial-" + Host() + "-" + std::to_string(child) + "-1.json");
  testing::WriteFileBytes(left, "half");
  EXPECT_EQ(RemoveStaleTemporaries(dir / "m.json").size(), 1u);
  waitpid(child, nullptr, 0);
}

TEST(TemporaryFiles, NamesSayWhatTheyAreAndWhoWritesThem) {
  const fs::path temp = TemporarySibling("dir/model.json", "partial", ".json");
  const std::string name = temp.filename().string();
  EXPECT_EQ(temp.parent_path(), "dir");
  EXPECT_EQ(name.rfind(".model.json.partial-" + Host() + "-" + std::to_string(getpid()) + "-", 0),
            0u)
      << name;
  EXPECT_EQ(temp.extension(), ".json");
}

TEST(TemporaryFiles, OnlyLeftoversOfEndedWritersOnThisHostAreRemoved) {
  testing::TempDir dir;
  const fs::path target = dir / "d.h5";
  const std::string prefix = ".d.h5.partial-" + Host() + "-";
  const fs::path dead = dir / (prefix + std::to_string(EndedPid()) + "-7.h5");
  const fs::path live = dir / (prefix + std::to_string(getpid()) + "-8.h5");
  const fs::path other_host = dir / ".d.h5.partial-elsewhere-1-9.h5";
  const fs::path dead_folder =
      dir / (".d.h5.old-" + Host() + "-" + std::to_string(EndedPid()) + "-3");
  const fs::path unrelated = dir / (".e.h5.partial-" + Host() + "-1-1");
  for (const fs::path& p : {dead, live, other_host, unrelated}) testing::WriteFileBytes(p, "x");
  fs::create_directories(dead_folder / "inner");
  testing::WriteFileBytes(target, "complete");

  const auto removed = RemoveStaleTemporaries(target);
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_FALSE(fs::exists(dead_folder));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_TRUE(fs::exists(unrelated));
  EXPECT_EQ(testing::ReadFileBytes(target), "complete");
}

TEST(TemporaryFiles, WriteAtomicallyCleansWhatAKilledRunLeft) {
  testing::TempDir dir;
  const fs::path target = dir / "m.json";
  const fs::path left =
      dir / (".m.json.partial-" + Host() + "-" + std::to_string(EndedPid()) + "-1.json");
  testing::WriteFileBytes(left, "half");
  WriteAtomically(target, [](const fs::path& temp) { WriteTextFile(temp, "whole"); });
  EXPECT_EQ(testing::ReadFileBytes(target), "whole");
  EXPECT_FALSE(fs::exists(left));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(TemporaryFiles, APartialFolderIsRemovedOnlyWhenAskedAndItsWriterHasEnded) {
  testing::TempDir dir;
  const fs::path out = dir / "synth";
  const fs::path partial = ClaimPartialFolder(out, false, "--discard-partial");
  EXPECT_EQ(partial, dir / "synth.partial");
  testing::WriteFileBytes(partial / "work.txt", "in progress");
  // This process is writing it: refused with or without the option.
  testing::ExpectErrorNamingFile([&] { ClaimPartialFolder(out, false, "--discard-partial"); },
                                 partial, "--discard-partial removes it");
  testing::ExpectErrorNamingFile([&] { ClaimPartialFolder(out, true, "--discard-partial"); },
                                 partial, "being written by a running job");
  EXPECT_TRUE(fs::exists(partial / "work.txt"));
  // Its writer killed: still refused unasked, removed when asked.
  testing::WriteFileBytes(partial / ".writer", Host() + " " + std::to_string(EndedPid()) + "\n");
  EXPECT_THROW(ClaimPartialFolder(out, false, "--discard-partial"), InputError);
  EXPECT_TRUE(fs::exists(partial / "work.txt"));
  ClaimPartialFolder(out, true, "--discard-partial");
  EXPECT_FALSE(fs::exists(partial / "work.txt"));
  FinishPartialFolder(partial, out);
  EXPECT_FALSE(fs::exists(partial));
  EXPECT_TRUE(fs::is_empty(out));  // without the writer mark
}

TEST(TemporaryFiles, ReplaceWithSwapsFoldersAndRemovesTheOldOne) {
  testing::TempDir dir;
  fs::create_directories(dir / "report");
  testing::WriteFileBytes(dir / "report" / "index.html", "old");
  fs::create_directories(dir / "new");
  testing::WriteFileBytes(dir / "new" / "index.html", "new");
  ReplaceWith(dir / "new", dir / "report");
  EXPECT_EQ(testing::ReadFileBytes(dir / "report" / "index.html"), "new");
  EXPECT_FALSE(fs::exists(dir / "new"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  fs::create_directories(dir / "first");
  ReplaceWith(dir / "first", dir / "absent");
  EXPECT_TRUE(fs::is_directory(dir / "absent"));
}

}  // namespace
}  // namespace tessera
