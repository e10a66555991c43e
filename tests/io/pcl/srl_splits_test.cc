// The official SRL split lists as a folder of pairs (ReadSrlSplitFolder): pairing by name, the
// headers, and one clear error naming the file for each way a folder can be wrong.
#include "io/pcl/srl_splits.h"

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/io/pcl/pcl_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorNamingFile;
using testing::TempDir;
using testing::WriteText;

std::string List(const std::string& category, int seed, const std::string& sequences,
                 const std::string& entries) {
  return "# Category: " + category + ", Random seed: " + std::to_string(seed) +
         " - Active sequences: [" + sequences + "] - Subsampling: 5 - Balance samples: True\n" +
         "# No. individuals: 2\n" + entries;
}

const char* const kSeq1 =
    "/data/person_001/person_001_1_1_cloud.pcd 1\n/data/person_002/person_002_1_4_cloud.pcd 0\n";

TEST(SrlActiveSequences, ReadsTheHeader) {
  SplitList list;
  list.header = {"Category: gender, Random seed: 2000 - Active sequences: [1, 2, 3] - Sub"};
  EXPECT_EQ(SrlActiveSequences(list, "x.txt"), (std::vector<int>{1, 2, 3}));
  list.header = {"Category: gender"};
  EXPECT_TRUE(SrlActiveSequences(list, "x.txt").empty());
  list.header = {"Active sequences: [1, two]"};
  ExpectErrorNamingFile([&] { SrlActiveSequences(list, "x.txt"); }, "x.txt", "two");
}

TEST(ReadSrlSplitFolder, PairsFlatNamesAndTheOfficialFolders) {
  TempDir dir;
  WriteText(dir / "long_hair_fold2000_train.txt", List("long_hair", 2000, "1", kSeq1));
  WriteText(dir / "long_hair_fold2000_test.txt", List("long_hair", 2000, "1", kSeq1));
  fs::create_directories(dir / "gender" / "fold2001");
  WriteText(dir / "gender" / "fold2001" / "train.txt", List("gender", 2001, "1, 2, 3", kSeq1));
  WriteText(dir / "gender" / "fold2001" / "val.txt", List("gender", 2001, "1, 2, 3", kSeq1));
  WriteText(dir / "folds_README.txt", "fold000 - fold004  only pose subset\n");
  WriteText(dir / "groundtruth.txt", "1 male 29 0 0 0 0 0 0 0 0 1\n");

  const std::vector<SrlSplitPair> pairs = ReadSrlSplitFolder(dir.path());
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].key, "gender/fold2001");
  EXPECT_EQ(pairs[0].category, "gender");
  EXPECT_EQ(pairs[0].sequences, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(pairs[0].train_file, dir / "gender" / "fold2001" / "train.txt");
  EXPECT_EQ(pairs[0].test_file, dir / "gender" / "fold2001" / "val.txt");
  EXPECT_EQ(pairs[1].key, "long_hair_fold2000");
  EXPECT_EQ(pairs[1].sequences, std::vector<int>{1});
  EXPECT_EQ(pairs[1].test_file, dir / "long_hair_fold2000_test.txt");
  EXPECT_EQ(pairs[1].train.entries.size(), 2u);
  EXPECT_EQ(pairs[1].train.seed, 2000);
}

TEST(ReadSrlSplitFolder, WithoutActiveSequencesTheEntriesSayWhich) {
  TempDir dir;
  WriteText(dir / "a_train.txt", "# Category: jacket\n/d/person_001_1_1_cloud.pcd 1\n");
  WriteText(dir / "a_val.txt", "# Category: jacket\n/d/person_002_2_3_cloud.pcd 0\n");
  const std::vector<SrlSplitPair> pairs = ReadSrlSplitFolder(dir.path());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].sequences, (std::vector<int>{1, 2}));
}

TEST(ReadSrlSplitFolder, BadFoldersAreOneErrorNamingTheFile) {
  TempDir dir;
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir / "missing"); }, dir / "missing",
                        "does not exist");
  WriteText(dir / "file.txt", "x\n");
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir / "file.txt"); }, dir / "file.txt",
                        "not a folder");
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, dir.path(),
                        "holds no SRL split lists");

  const fs::path train = dir / "g_train.txt", test = dir / "g_test.txt";
  WriteText(train, List("gender", 1, "1", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, train, "has no test list");
  WriteText(test, List("gender", 1, "1", "/d/person_001_1_1_cloud.pcd yes\n"));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, test, ":3: label 'yes'");
  WriteText(test, "# Category: gender\nnot a list at all\n");
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, test, ":2: 'not a list at'");
  WriteText(test, "# Category: gender\n");
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, test, "lists no samples");
  WriteText(test, List("long_hair", 1, "1", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, train,
                        "category 'gender' differs");
  WriteText(test, List("gender", 2, "1", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, train, "seed 1 differs from 2");
  WriteText(test, List("gender", 1, "1, 2, 3", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, train,
                        "active sequences [1] differ");
  WriteText(test, List("gender", 1, "1", "/d/person_003_4_1_cloud.pcd 1\n"));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, test,
                        "person_003_4_1_cloud.pcd of sequence 4");
  WriteText(test, "/d/person_003_1_1_cloud.pcd 1\n");
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, test, "names no category");
  WriteText(test, List("gender", 1, "1", kSeq1));
  WriteText(dir / "g_val.txt", List("gender", 1, "1", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, dir / "g_val.txt",
                        "second test list");
  fs::remove(dir / "g_val.txt");
  WriteText(dir / "extra.txt", List("gender", 1, "1", kSeq1));
  ExpectErrorNamingFile([&] { ReadSrlSplitFolder(dir.path()); }, dir / "extra.txt",
                        "neither train nor test");
  fs::remove(dir / "extra.txt");
  EXPECT_EQ(ReadSrlSplitFolder(dir.path()).size(), 1u);
}

// The real list of the SRL repository pairs with a copy of itself as its test side.
TEST(ReadSrlSplitFolder, ReadsTheRealExampleList) {
  TESSERA_REQUIRE_REALDATA(example, "srl/example_long_hair_fold2000_train.txt");
  TempDir dir;
  fs::copy_file(example, dir / example.filename());
  fs::copy_file(example, dir / "example_long_hair_fold2000_val.txt");
  fs::copy_file(example.parent_path() / "folds_README.txt", dir / "folds_README.txt");
  const std::vector<SrlSplitPair> pairs = ReadSrlSplitFolder(dir.path());
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].key, "example_long_hair_fold2000");
  EXPECT_EQ(pairs[0].category, "long_hair");
  EXPECT_EQ(pairs[0].sequences, std::vector<int>{1});
  EXPECT_EQ(pairs[0].train.entries.size(), 514u);
}

}  // namespace
}  // namespace tessera
