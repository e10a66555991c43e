#include "io/files/content_hash.h"

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/files/output_file.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {
namespace fs = std::filesystem;

int MemoFiles(const fs::path& folder) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    n += entry.path().filename().string().rfind("hash-", 0) == 0 ? 1 : 0;
  return n;
}

// The memo of docs/feature_cache.md (Key): kept in the memo folder, trusted for the same version
// of the file only, and never for an edited one.
TEST(ContentHash, IsKeptInTheMemoFolderAndReadAgainWhenTheFileChanges) {
  testing::TempDir dir;
  const fs::path file = dir / "data.bin", memo = dir / "memo";
  WriteTextFile(file, "first content");
  const std::string first = FileContentHash(file, memo);
  EXPECT_EQ(first.rfind("crc32:", 0), 0u);
  EXPECT_NE(first.find(",bytes:13"), std::string::npos);
  ASSERT_EQ(MemoFiles(memo), 1);
  EXPECT_EQ(FileContentHash(file, memo), first);
  EXPECT_EQ(FileContentHash(file), first);

  // Same size, other bytes: the change time moves, so the file is read again.
  WriteTextFile(file, "other content");
  const std::string second = FileContentHash(file, memo);
  EXPECT_NE(second, first);
  EXPECT_EQ(MemoFiles(memo), 2);
  EXPECT_THROW(FileContentHash(dir / "missing.bin", memo), InputError);
}

TEST(ContentHash, AnUnwritableMemoFolderOnlyCostsTime) {
  testing::TempDir dir;
  const fs::path file = dir / "data.bin";
  WriteTextFile(file, "content");
  WriteTextFile(dir / "not_a_folder", "x");
  EXPECT_EQ(FileContentHash(file, dir / "not_a_folder" / "memo"), FileContentHash(file));
}

}  // namespace
}  // namespace tessera
