#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/pcd/pcd_file.h"
#include "io/pcl/srl_files.h"
#include "io/pcl/srl_splits.h"
#include "io/readers/format_readers.h"
#include "tests/io/pcl/pcl_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorNamingFile;
using testing::TempDir;
using testing::WriteText;

const char* const kPose =
    "position_x 2.5\nposition_y -0.25\nvelocity_x 0.1\nvelocity_y NaN\ntheta_deg 45\n"
    "sensor_distance 2.51\n";

const char* const kGroundtruth =
    "# id gender age unused has_glasses has_jacket has_hat unused unused has_long_sleeves "
    "has_long_hair has_long_trousers\n"
    "1\tmale\t29   0   1   0   0   0   0   1   0   1\n"
    "2\tfemale\t34   1   0   1   1   0   0   1   1   0\n"
    "3\tmale\t25   0   0   0   0   0   0   0   0   1\n";

const char* const kSplit =
    "# Category: long_hair, Random seed: 2000 - Active sequences: [1]\n"
    "# No. individuals: 2\n"
    "/home/someone/srl/person_002/person_002_1_3_cloud.pcd 1\n"
    "/home/someone/srl/person_001/person_001_1_0_cloud.pcd 0\n";

// root/kinect2/clouds/person_00X/..., groundtruth.txt and a split list at the root.
void WriteSrlFolder(const fs::path& root) {
  const fs::path clouds = root / "kinect2" / "clouds";
  fs::create_directories(clouds / "person_001");
  fs::create_directories(clouds / "person_002");
  WritePcd(clouds / "person_001" / "person_001_2_5_cloud.pcd", testing::SyntheticCrop(),
           PcdEncoding::kBinary);
  WritePcd(clouds / "person_001" / "person_001_1_0_cloud.pcd", testing::SyntheticCrop(),
           PcdEncoding::kBinary);
  WriteText(clouds / "person_001" / "person_001_1_0_pose.txt", kPose);
  WritePcd(clouds / "person_002" / "person_002_1_3_cloud.pcd", testing::SyntheticCrop(),
           PcdEncoding::kBinary);
  WriteText(clouds / "person_002" / "person_002_1_3_pose.txt", kPose);
  WriteText(root / "groundtruth.txt", kGroundtruth);
  WriteText(root / "long_hair_fold2000_train.txt", kSplit);
  WriteText(root / "notes.txt", "# just notes\nnothing here\n");
}

int LabelOf(const RecordingIndex& index, const std::string& person, const std::string& attribute) {
  for (const ReferenceLabel& label : index.reference_labels) {
    if (label.person_code == person && label.attribute == attribute) return label.value;
  }
  return -9;
}

TEST(IndexSrl, ReadsCropsPosesLabelsAndSplits) {
  TempDir dir;
  WriteSrlFolder(dir.path());
  const RecordingIndex index = IndexSrl(dir.path(), {});
  EXPECT_EQ(index.format, RecordingFormat::kSrl);
  EXPECT_EQ(index.dataset, "srl");
  EXPECT_TRUE(index.frames_are_crops);
  EXPECT_FALSE(index.intrinsics.has_value());
  ASSERT_EQ(index.frames.size(), 3u);
  // Ordered by person, sequence, frame.
  const FrameEntry& first = index.frames[0];
  EXPECT_EQ(first.index, 0);
  EXPECT_EQ(first.sequence, 1);
  EXPECT_EQ(first.cloud, fs::path("kinect2/clouds/person_001/person_001_1_0_cloud.pcd"));
  ASSERT_EQ(first.persons.size(), 1u);
  EXPECT_EQ(first.persons[0].person_code, "person_001");
  ASSERT_TRUE(first.crop_pose.has_value());
  EXPECT_EQ(first.crop_pose->position_x, 2.5);
  EXPECT_EQ(first.crop_pose->position_y, -0.25);
  EXPECT_FALSE(first.crop_pose->velocity_y.has_value());
  EXPECT_EQ(first.crop_pose->theta_deg, 45.0);
  EXPECT_EQ(first.crop_pose->sensor_distance, 2.51);
  EXPECT_EQ(index.frames[1].sequence, 2);
  EXPECT_FALSE(index.frames[1].crop_pose.has_value());
  EXPECT_EQ(index.frames[2].persons[0].person_code, "person_002");
  EXPECT_EQ(index.sequence_kind, "srl");

  ASSERT_EQ(index.persons.size(), 2u);
  EXPECT_EQ(index.persons[0].code, "person_001");
  EXPECT_EQ(index.reference_source, "srl_groundtruth");
  EXPECT_EQ(index.reference_labels.size(), 14u);  // 7 attributes of the 2 persons present
  EXPECT_EQ(LabelOf(index, "person_001", "gender"), 1);
  EXPECT_EQ(LabelOf(index, "person_001", "glasses"), 1);
  EXPECT_EQ(LabelOf(index, "person_001", "long_sleeves"), 1);
  EXPECT_EQ(LabelOf(index, "person_001", "long_trousers"), 1);
  EXPECT_EQ(LabelOf(index, "person_002", "gender"), 0);
  EXPECT_EQ(LabelOf(index, "person_002", "jacket"), 1);
  EXPECT_EQ(LabelOf(index, "person_002", "hat"), 1);
  EXPECT_EQ(LabelOf(index, "person_002", "long_hair"), 1);
  EXPECT_EQ(LabelOf(index, "person_002", "long_trousers"), 0);
  EXPECT_EQ(LabelOf(index, "person_003", "gender"), -9);  // not in the folder

  ASSERT_EQ(index.split_lists.size(), 1u);
  const SplitList& split = index.split_lists[0];
  EXPECT_EQ(split.name, "long_hair_fold2000_train");
  EXPECT_EQ(split.category, "long_hair");
  EXPECT_EQ(split.seed, 2000);
  ASSERT_EQ(split.entries.size(), 2u);
  EXPECT_EQ(split.entries[0].file_name, "person_002_1_3_cloud.pcd");
  EXPECT_EQ(split.entries[0].person_code, "person_002");
  EXPECT_EQ(split.entries[0].frame, 3);
  EXPECT_EQ(split.entries[0].label, 1);
  EXPECT_EQ(split.entries[1].label, 0);
  ASSERT_EQ(index.warnings.size(), 1u);  // one crop without a pose file
}

TEST(IndexSrl, PersonFoldersDirectlyInTheFolderWork) {
  TempDir dir;
  fs::create_directories(dir / "person_093");
  WritePcd(dir / "person_093" / "person_093_3_12_cloud.pcd", testing::SyntheticCrop(),
           PcdEncoding::kBinary);
  const RecordingIndex index = IndexSrl(dir.path(), {});
  ASSERT_EQ(index.frames.size(), 1u);
  EXPECT_EQ(index.sequence_kind, "srl_3");
  EXPECT_TRUE(index.reference_labels.empty());
  EXPECT_EQ(index.warnings.size(), 2u);  // no pose, no groundtruth
}

TEST(IndexSrl, MalformedPoseIsRefusedWithItsLine) {
  TempDir dir;
  WriteSrlFolder(dir.path());
  const fs::path pose = dir / "kinect2/clouds/person_002/person_002_1_3_pose.txt";
  WriteText(pose, "position_x 1\nposition_y 2\nvelocity_x fast\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, pose, ":3: 'fast' is not a number");
  WriteText(pose, "position_x 1\nposition_y 2\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, pose, "2 of the 6");
  WriteText(pose, "position_x 1\nspeed 2\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, pose, ":2:");
}

TEST(IndexSrl, MalformedGroundtruthIsRefusedWithItsLine) {
  TempDir dir;
  WriteSrlFolder(dir.path());
  WriteText(dir / "groundtruth.txt",
            "# header\n1 male 29 0 0 0 0 0 0 0 0 1\n2 robot 1 0 0 0 0 0 0 0 0 1\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, dir / "groundtruth.txt", ":3: gender");
  WriteText(dir / "groundtruth.txt", "1 male 29 0 0 0 0 0 0 0 0\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, dir / "groundtruth.txt", ":1: has 11");
  WriteText(dir / "groundtruth.txt", "1 male 29 0 0 2 0 0 0 0 0 1\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, dir / "groundtruth.txt", "jacket");
  WriteText(dir / "groundtruth.txt", "1 male 29 0 0 0 0 0 0 0 0 1\n1 male 29 0 0 0 0 0 0 0 0 1\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, dir / "groundtruth.txt", "twice");
}

TEST(IndexSrl, MalformedSplitListIsRefusedWithItsLine) {
  TempDir dir;
  WriteSrlFolder(dir.path());
  WriteText(dir / "long_hair_fold2000_train.txt",
            std::string(kSplit) + "/x/person_001_1_0_cloud.pcd 2\n");
  ExpectErrorNamingFile([&] { IndexSrl(dir.path(), {}); }, dir / "long_hair_fold2000_train.txt",
                        ":5: label");
}

TEST(IndexSrl, FolderWithoutCropsIsRefused) {
  TempDir dir;
  WriteText(dir / "groundtruth.txt", kGroundtruth);
  EXPECT_THROW(IndexSrl(dir.path(), {}), InputError);
}

TEST(SrlNames, ParseTheLayout) {
  const auto name = srl::ParseCloudName("person_093_1_12_cloud.pcd");
  ASSERT_TRUE(name.has_value());
  EXPECT_EQ(name->person, 93);
  EXPECT_EQ(name->sequence, 1);
  EXPECT_EQ(name->frame, 12);
  EXPECT_FALSE(srl::ParseCloudName("person_093_1_12_pose.txt"));
  EXPECT_EQ(srl::PersonCode(7), "person_007");
  EXPECT_EQ(srl::PersonCode(921), "person_921");
}

}  // namespace
}  // namespace tessera
