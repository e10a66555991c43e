#include <gtest/gtest.h>

#include "core/util/error.h"
#include "io/pcd/pcd_file.h"
#include "io/readers/format_readers.h"
#include "tests/io/pcl/pcl_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::TempDir;
using testing::WriteText;

const Intrinsics kPcdCamera{32, 24, 30.0, 31.0, 15.25, 11.5};

TEST(IndexPcd, SingleOrganizedFileEstimatesItsIntrinsics) {
  TempDir dir;
  WritePcd(dir / "scan.pcd", testing::SyntheticFrame(kPcdCamera), PcdEncoding::kBinary);
  const RecordingIndex index = IndexPcd(dir / "scan.pcd", {});
  EXPECT_EQ(index.format, RecordingFormat::kPcd);
  EXPECT_EQ(index.root, dir.path());
  EXPECT_EQ(index.name, "scan");
  EXPECT_FALSE(index.frames_are_crops);
  ASSERT_EQ(index.frames.size(), 1u);
  EXPECT_EQ(index.frames[0].cloud, "scan.pcd");
  EXPECT_TRUE(index.frames[0].depth.empty());
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_EQ(index.intrinsics->width, 32);
  EXPECT_EQ(index.intrinsics->height, 24);
  EXPECT_NEAR(index.intrinsics->fx, kPcdCamera.fx, 1e-3);
  EXPECT_NEAR(index.intrinsics->fy, kPcdCamera.fy, 1e-3);
  EXPECT_NEAR(index.intrinsics->cx, kPcdCamera.cx, 1e-3);
  EXPECT_NEAR(index.intrinsics->cy, kPcdCamera.cy, 1e-3);
  EXPECT_TRUE(index.warnings.empty());
}

TEST(IndexPcd, FolderIsOneFramePerFileInNameOrderWithTheSiblingXml) {
  TempDir dir;
  for (const char* name : {"frame_20121214T142255.900000", "frame_20121214T142255.814212",
                           "frame_20121214T142256.000001"}) {
    WritePcd(dir / (std::string(name) + ".pcd"), testing::SyntheticFrame(kPcdCamera),
             PcdEncoding::kBinaryCompressed);
  }
  WriteText(dir / "frame_20121214T142255.814212.xml",
            "<depth><focal_length_x>29</focal_length_x><focal_length_y>29.5</focal_length_y>"
            "<principal_point_x>16</principal_point_x><principal_point_y>12</principal_point_y>"
            "</depth>");
  WriteText(dir / "notes.txt", "not a cloud");
  const RecordingIndex index = IndexPcd(dir.path(), {});
  ASSERT_EQ(index.frames.size(), 3u);
  EXPECT_EQ(index.frames[0].cloud, "frame_20121214T142255.814212.pcd");
  EXPECT_EQ(index.frames[2].cloud, "frame_20121214T142256.000001.pcd");
  EXPECT_EQ(index.frames[1].index, 1);
  EXPECT_NEAR(index.frames[0].timestamp, 1355494975.814212, 1e-5);
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_EQ(index.intrinsics->fx, 29.0);  // the XML wins over the cloud's own fit
  EXPECT_EQ(index.intrinsics->cy, 12.0);
  EXPECT_EQ(index.intrinsics->width, 32);
}

TEST(IndexPcd, OptionIntrinsicsOverrideTheFile) {
  TempDir dir;
  WritePcd(dir / "scan.pcd", testing::SyntheticFrame(kPcdCamera), PcdEncoding::kAscii);
  ReaderOptions options;
  options.intrinsics = Intrinsics{0, 0, 100.0, 100.0, 10.0, 10.0};
  const RecordingIndex index = IndexPcd(dir / "scan.pcd", options);
  EXPECT_EQ(index.intrinsics->fx, 100.0);
  EXPECT_EQ(index.intrinsics->width, 32);
}

TEST(IndexPcd, NonPinholeOrganizedCloudGetsTheKinectDefaultWithAWarning) {
  TempDir dir;
  PointCloud cloud = testing::SyntheticCrop();
  cloud.width = 20;
  cloud.height = 10;
  cloud.xyz.resize(3 * 200);
  cloud.rgb.resize(3 * 200);
  WritePcd(dir / "odd.pcd", cloud, PcdEncoding::kBinary);
  const RecordingIndex index = IndexPcd(dir / "odd.pcd", {});
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_EQ(index.intrinsics->cx, 9.5);
  EXPECT_EQ(index.intrinsics->fx, 525.0 * 20 / 640);
  ASSERT_EQ(index.warnings.size(), 1u);
  EXPECT_NE(index.warnings[0].find("Kinect"), std::string::npos);
}

TEST(IndexPcd, UnorganizedCloudsAreCrops) {
  TempDir dir;
  WritePcd(dir / "b.pcd", testing::SyntheticCrop(), PcdEncoding::kBinary);
  WritePcd(dir / "a.pcd", testing::SyntheticCrop(), PcdEncoding::kBinary);
  const RecordingIndex index = IndexPcd(dir.path(), {});
  EXPECT_TRUE(index.frames_are_crops);
  EXPECT_FALSE(index.intrinsics.has_value());
  ASSERT_EQ(index.frames.size(), 2u);
  EXPECT_EQ(index.frames[0].cloud, "a.pcd");
  EXPECT_LT(index.frames[0].timestamp, index.frames[1].timestamp);
}

TEST(IndexPcd, MixedFolderIsRefused) {
  TempDir dir;
  WritePcd(dir / "a.pcd", testing::SyntheticFrame(kPcdCamera), PcdEncoding::kBinary);
  WritePcd(dir / "b.pcd", testing::SyntheticCrop(), PcdEncoding::kBinary);
  EXPECT_THROW(IndexPcd(dir.path(), {}), InputError);
}

TEST(IndexPcd, EmptyFolderAndBadFilesAreRefused) {
  TempDir dir;
  EXPECT_THROW(IndexPcd(dir.path(), {}), InputError);
  WriteText(dir / "bad.pcd", "hello\n");
  try {
    IndexPcd(dir.path(), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), (dir / "bad.pcd").string());
  }
}

}  // namespace
}  // namespace tessera
