#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/util/error.h"
#include "io/pcd/pcd_file.h"
#include "io/pcl/cloud_formats.h"
#include "io/readers/format_readers.h"
#include "tests/io/pcl/pcl_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteText;

const Intrinsics kGrabberCamera{32, 24, 30.0, 30.0, 16.0, 12.0};

const char* const kXml =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<rgb>\n\t<focal_length_x>99</focal_length_x>\n"
    "</rgb>\n<depth>\n\t<focal_length_x>30</focal_length_x>\n\t<focal_length_y>30</"
    "focal_length_y>\n"
    "\t<principal_point_x>16</principal_point_x>\n\t<principal_point_y>12</principal_point_y>\n"
    "\t<z_multiplication_factor>0.001</z_multiplication_factor>\n</depth>\n";

void WriteTiffPair(const fs::path& folder, const std::string& stamp) {
  cv::imwrite((folder / ("frame_" + stamp + "_depth.tiff")).string(),
              cv::Mat(24, 32, CV_16UC1, cv::Scalar(1500)));
  cv::imwrite((folder / ("frame_" + stamp + "_rgb.tiff")).string(),
              cv::Mat(24, 32, CV_8UC3, cv::Scalar(10, 20, 30)));
}

void WriteCloud(const fs::path& folder, const std::string& stamp) {
  WritePcd(folder / ("frame_" + stamp + ".pcd"), testing::SyntheticFrame(kGrabberCamera),
           PcdEncoding::kBinaryCompressed);
}

TEST(GrabberStamp, IsSecondsSinceTheEpochInUtc) {
  const auto seconds = cloud_formats::ParseGrabberStamp("20121214T142255.814212");
  ASSERT_TRUE(seconds.has_value());
  EXPECT_NEAR(*seconds, 1355494975.814212, 1e-6);
  EXPECT_EQ(cloud_formats::ParseGrabberStamp("19700101T000001"), 1.0);
  EXPECT_FALSE(cloud_formats::ParseGrabberStamp("20121314T142255.8"));  // month 13
  EXPECT_FALSE(cloud_formats::ParseGrabberStamp("20121214-142255"));
  EXPECT_FALSE(cloud_formats::ParseGrabberStamp("20121214T142255.x"));
  EXPECT_EQ(cloud_formats::StampOfFileName("frame_20121214T142255.814212_depth.tiff"),
            "20121214T142255.814212");
  EXPECT_EQ(cloud_formats::StampOfFileName("frame_20121214T142255.814212.pcd"),
            "20121214T142255.814212");
  EXPECT_EQ(cloud_formats::StampOfFileName("scan_20121214T142255.pcd"), "");
}

TEST(IndexGrabber, PcdAndTiffPairOfOneStampAreOneFrame) {
  TempDir dir;
  const std::string a = "20121214T142255.814212", b = "20121214T142256.014212",
                    c = "20121214T142256.214212", d = "20121214T142256.414212";
  WriteCloud(dir.path(), a);
  WriteTiffPair(dir.path(), a);
  WriteText(dir / ("frame_" + a + ".xml"), kXml);
  WriteCloud(dir.path(), b);     // cloud only
  WriteTiffPair(dir.path(), c);  // images only
  cv::imwrite((dir / ("frame_" + d + "_rgb.tiff")).string(), cv::Mat(24, 32, CV_8UC3));
  WriteText(dir / "README", "other files are left alone");

  const RecordingIndex index = IndexGrabber(dir.path(), {});
  EXPECT_EQ(index.format, RecordingFormat::kGrabber);
  EXPECT_FALSE(index.frames_are_crops);
  ASSERT_EQ(index.frames.size(), 3u);
  const FrameEntry& first = index.frames[0];
  EXPECT_EQ(first.cloud, "frame_" + a + ".pcd");
  EXPECT_EQ(first.depth, "frame_" + a + "_depth.tiff");
  EXPECT_EQ(first.rgb, "frame_" + a + "_rgb.tiff");
  EXPECT_NEAR(first.timestamp, 1355494975.814212, 1e-6);
  EXPECT_EQ(index.frames[1].cloud, "frame_" + b + ".pcd");
  EXPECT_TRUE(index.frames[1].depth.empty());
  EXPECT_TRUE(index.frames[2].cloud.empty());
  EXPECT_EQ(index.frames[2].depth, "frame_" + c + "_depth.tiff");
  EXPECT_EQ(index.frames[2].index, 2);
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_EQ(index.intrinsics->fx, 30.0);  // the <depth> section, not <rgb>
  EXPECT_EQ(index.intrinsics->cx, 16.0);
  EXPECT_EQ(index.intrinsics->width, 32);
  EXPECT_EQ(index.intrinsics->height, 24);
  EXPECT_DOUBLE_EQ(index.depth_scale, 0.001);
  ASSERT_EQ(index.warnings.size(), 1u);  // the RGB image without depth
  EXPECT_NE(index.warnings[0].find("RGB"), std::string::npos);
}

TEST(IndexGrabber, CloudsWithoutXmlGetIntrinsicsFromTheCloud) {
  TempDir dir;
  WriteCloud(dir.path(), "20121214T142255.814212");
  const RecordingIndex index = IndexGrabber(dir.path(), {});
  ASSERT_TRUE(index.intrinsics.has_value());
  EXPECT_NEAR(index.intrinsics->fx, 30.0, 1e-3);
  EXPECT_NEAR(index.intrinsics->cy, 12.0, 1e-3);
  EXPECT_TRUE(index.warnings.empty());
}

TEST(IndexGrabber, ImagesWithoutXmlGetTheKinectDefault) {
  TempDir dir;
  WriteTiffPair(dir.path(), "20121214T142255.814212");
  const RecordingIndex index = IndexGrabber(dir.path(), {});
  EXPECT_EQ(index.intrinsics->fx, 525.0 * 32 / 640);
  EXPECT_EQ(index.warnings.size(), 1u);
}

TEST(IndexGrabber, BadXmlAndEmptyFoldersAreRefused) {
  TempDir dir;
  EXPECT_THROW(IndexGrabber(dir.path(), {}), InputError);
  WriteTiffPair(dir.path(), "20121214T142255.814212");
  WriteText(dir / "frame_20121214T142255.814212.xml",
            "<depth><focal_length_x>abc</focal_length_x>");
  try {
    IndexGrabber(dir.path(), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), (dir / "frame_20121214T142255.814212.xml").string());
    EXPECT_NE(std::string(e.what()).find("focal_length_x"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera
