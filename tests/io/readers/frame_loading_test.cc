#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/util/error.h"
#include "io/pcd/pcd_file.h"
#include "io/readers/recording.h"
#include "tests/io/readers/reader_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteImage;

// A frame of the Tessera layout without index files: LoadFrame needs only the source and entry.
struct LooseFrame {
  FrameSource source;
  FrameEntry entry;
};

LooseFrame WriteFrame(const TempDir& dir, int width = 8, int height = 6) {
  LooseFrame frame;
  frame.source.format = RecordingFormat::kTessera;
  frame.source.root = dir.path();
  frame.source.intrinsics = Intrinsics{width, height, 5.0, 5.0, 3.5, 2.5};
  frame.source.depth_scale = 0.001;
  frame.entry.index = 7;
  frame.entry.timestamp = 0.7;
  frame.entry.depth = "depth/000007.png";
  frame.entry.rgb = "rgb/000007.png";
  frame.entry.mask = "masks/000007.png";
  cv::Mat depth = testing::DepthImage(width, height, 2000);
  depth.at<uint16_t>(1, 2) = 0;
  WriteImage(dir / "depth/000007.png", depth);
  cv::Mat bgr = testing::BgrImage(width, height, {255, 0, 0});  // blue
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 255};                        // one red pixel, in B, G, R
  WriteImage(dir / "rgb/000007.png", bgr);
  cv::Mat mask(height, width, CV_16UC1, cv::Scalar(0));
  mask.at<uint16_t>(3, 4) = 2;
  WriteImage(dir / "masks/000007.png", mask);
  return frame;
}

void ExpectBothRefuse(const LooseFrame& frame, const std::string& where, const std::string& what) {
  ExpectInputError([&] { CheckFrameFiles(frame.source, frame.entry); }, where, what);
  ExpectInputError([&] { LoadFrame(frame.source, frame.entry); }, where, what);
}

TEST(LoadFrame, ColourComesInRgbOrder) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  const Frame loaded = LoadFrame(frame.source, frame.entry);
  ASSERT_EQ(loaded.rgb.type(), CV_8UC3);
  EXPECT_EQ(loaded.rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(loaded.rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(0, 0, 255));
}

TEST(LoadFrame, DepthIsInMetresWithNanForZero) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  const Frame loaded = LoadFrame(frame.source, frame.entry);
  ASSERT_EQ(loaded.depth.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(loaded.depth.at<float>(0, 0), 2.0f);
  EXPECT_TRUE(std::isnan(loaded.depth.at<float>(1, 2)));
  EXPECT_EQ(loaded.index, 7);
  EXPECT_DOUBLE_EQ(loaded.timestamp, 0.7);
  EXPECT_EQ(loaded.intrinsics.width, 8);
}

TEST(LoadFrame, MaskIsUint16PersonNumbers) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  const Frame loaded = LoadFrame(frame.source, frame.entry);
  ASSERT_EQ(loaded.mask.type(), CV_16UC1);
  EXPECT_EQ(loaded.mask.at<uint16_t>(3, 4), 2);
  EXPECT_EQ(cv::countNonZero(loaded.mask), 1);
}

TEST(CheckFrameFiles, AcceptsAGoodFrame) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  EXPECT_NO_THROW(CheckFrameFiles(frame.source, frame.entry));
}

TEST(BadFrame, EightBitDepthIsRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  WriteImage(dir / "depth/000007.png", cv::Mat(6, 8, CV_8UC1, cv::Scalar(20)));
  ExpectBothRefuse(frame, "depth/000007.png", "depth image is 8-bit");
}

TEST(BadFrame, ColourDepthIsRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  WriteImage(dir / "depth/000007.png", cv::Mat(6, 8, CV_16UC3, cv::Scalar(20, 20, 20)));
  ExpectBothRefuse(frame, "depth/000007.png", "depth must be one 16-bit channel");
}

TEST(BadFrame, RgbOfAnotherSizeThanDepthIsRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  WriteImage(dir / "rgb/000007.png", testing::BgrImage(10, 6, {0, 0, 0}));
  ExpectBothRefuse(frame, "rgb/000007.png", "RGB image is 10x6 but the frame's depth image is 8x6");
}

TEST(BadFrame, MaskOfAnotherSizeIsRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  WriteImage(dir / "masks/000007.png", cv::Mat(5, 8, CV_16UC1, cv::Scalar(0)));
  ExpectBothRefuse(frame, "masks/000007.png", "mask is 8x5");
}

TEST(BadFrame, DepthOfAnotherSizeThanTheIntrinsicsIsRefused) {
  TempDir dir;
  LooseFrame frame = WriteFrame(dir);
  frame.source.intrinsics->width = 640;
  ExpectBothRefuse(frame, "depth/000007.png", "the recording's intrinsics are for 640x6");
}

TEST(BadFrame, MissingFilesAreRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  fs::remove(dir / "rgb/000007.png");
  ExpectBothRefuse(frame, "rgb/000007.png", "file is missing");
  fs::remove(dir / "depth/000007.png");
  ExpectBothRefuse(frame, "depth/000007.png", "file is missing");
}

TEST(BadFrame, CorruptPngIsRefused) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  testing::WriteFileBytes(dir / "depth/000007.png", "this is not a PNG at all");
  ExpectBothRefuse(frame, "depth/000007.png", "not a PNG file");
}

TEST(BadFrame, TruncatedPngFailsToDecode) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir, 64, 48);
  cv::Mat noise(48, 64, CV_16UC1);
  cv::randu(noise, 1, 60000);
  WriteImage(dir / "depth/000007.png", noise);
  const std::string bytes = testing::ReadFileBytes(dir / "depth/000007.png");
  testing::WriteFileBytes(dir / "depth/000007.png", bytes.substr(0, bytes.size() / 2));
  // The header is intact, so only decoding can tell.
  EXPECT_NO_THROW(CheckFrameFiles(frame.source, frame.entry));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { LoadFrame(frame.source, frame.entry); }, "depth/000007.png",
                   "corrupt PNG data");
  // Bad input gives one line at the CLI's edge: libpng must not print its own.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(BadFrame, CorruptPngHeaderIsRefusedByTheCheck) {
  TempDir dir;
  const LooseFrame frame = WriteFrame(dir);
  std::string bytes = testing::ReadFileBytes(dir / "depth/000007.png");
  bytes[18] = static_cast<char>(bytes[18] ^ 0x5a);  // inside IHDR: its CRC no longer matches
  testing::WriteFileBytes(dir / "depth/000007.png", bytes);
  ExpectInputError([&] { CheckFrameFiles(frame.source, frame.entry); }, "depth/000007.png",
                   "corrupt PNG header");
}

TEST(BadFrame, FrameWithoutDepthOrCloudIsRefused) {
  TempDir dir;
  LooseFrame frame = WriteFrame(dir);
  frame.entry.depth.clear();
  ExpectBothRefuse(frame, dir.path().string(), "neither a depth image nor a cloud");
}

TEST(LoadFrame, SixteenBitTiffDepthLoads) {
  TempDir dir;
  LooseFrame frame = WriteFrame(dir);
  frame.entry.depth = "frame_depth.tiff";
  frame.entry.rgb = "frame_rgb.tiff";
  WriteImage(dir / "frame_depth.tiff", testing::DepthImage(8, 6, 1234));
  WriteImage(dir / "frame_rgb.tiff", testing::BgrImage(8, 6, {0, 0, 255}));
  CheckFrameFiles(frame.source, frame.entry);
  const Frame loaded = LoadFrame(frame.source, frame.entry);
  EXPECT_FLOAT_EQ(loaded.depth.at<float>(5, 7), 1.234f);
  EXPECT_EQ(loaded.rgb.at<cv::Vec3b>(5, 7), cv::Vec3b(255, 0, 0));
  WriteImage(dir / "frame_depth.tiff", cv::Mat(6, 8, CV_8UC1, cv::Scalar(3)));
  ExpectBothRefuse(frame, "frame_depth.tiff", "depth image is 8-bit");
}

TEST(LoadFrame, RealGrabberTiffsLoad) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  fs::path depth;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().string().ends_with("_depth.tiff")) depth = entry.path().filename();
  }
  ASSERT_FALSE(depth.empty());
  FrameSource source;
  source.format = RecordingFormat::kGrabber;
  source.root = folder;
  source.intrinsics = Intrinsics{640, 480, 525.0, 525.0, 320.0, 240.0};
  FrameEntry entry;
  entry.depth = depth;
  std::string rgb = depth.string();
  rgb.replace(rgb.find("_depth"), 6, "_rgb");
  entry.rgb = rgb;
  CheckFrameFiles(source, entry);
  const Frame frame = LoadFrame(source, entry);
  EXPECT_EQ(frame.depth.cols, 640);
  EXPECT_EQ(frame.rgb.type(), CV_8UC3);
  // A laptop and a box on a carpet 0.7-1.7 m away (realdata/README.md).
  double low = 0, high = 0;
  cv::Mat valid = frame.depth == frame.depth;  // NaN != NaN
  cv::minMaxLoc(frame.depth, &low, &high, nullptr, nullptr, valid);
  EXPECT_GT(low, 0.3);
  EXPECT_LT(high, 5.0);
}

// A 4x3 organized camera-frame cloud: z = 1 m + 0.1 m per column, one NaN point, red points.
PointCloud SmallOrganizedCloud() {
  PointCloud cloud;
  cloud.width = 4;
  cloud.height = 3;
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      const float z = 1.0f + 0.1f * static_cast<float>(u);
      const bool missing = u == 1 && v == 2;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      cloud.xyz.insert(cloud.xyz.end(),
                       {missing ? nan : 0.1f * z, missing ? nan : 0.2f * z, missing ? nan : z});
      cloud.rgb.insert(cloud.rgb.end(), {255, 0, 0});
    }
  }
  return cloud;
}

TEST(LoadFrame, OrganizedPcdFrameGetsItsDepthFromZ) {
  TempDir dir;
  WritePcd(dir / "frame_1.pcd", SmallOrganizedCloud(), PcdEncoding::kBinary);
  FrameSource source;
  source.format = RecordingFormat::kPcd;
  source.root = dir.path();
  source.intrinsics = Intrinsics{4, 3, 5.0, 5.0, 1.5, 1.0};
  FrameEntry entry;
  entry.cloud = "frame_1.pcd";
  CheckFrameFiles(source, entry);
  const Frame frame = LoadFrame(source, entry);
  ASSERT_EQ(frame.depth.type(), CV_32FC1);
  ASSERT_EQ(frame.depth.cols, 4);
  EXPECT_FLOAT_EQ(frame.depth.at<float>(0, 3), 1.3f);
  EXPECT_TRUE(std::isnan(frame.depth.at<float>(2, 1)));
  ASSERT_EQ(frame.rgb.type(), CV_8UC3);
  EXPECT_EQ(frame.rgb.at<cv::Vec3b>(1, 1), cv::Vec3b(255, 0, 0));
}

TEST(BadFrame, UnorganizedPcdIsNotAFrame) {
  TempDir dir;
  PointCloud cloud = SmallOrganizedCloud();
  cloud.width = 12;
  cloud.height = 1;
  WritePcd(dir / "crop.pcd", cloud, PcdEncoding::kAscii);
  LooseFrame frame;
  frame.source.format = RecordingFormat::kPcd;
  frame.source.root = dir.path();
  frame.entry.cloud = "crop.pcd";
  ExpectBothRefuse(frame, "crop.pcd", "not an organized cloud");
}

TEST(LoadFrame, RealGrabberPcdAndTiffGiveTheSameDepth) {
  TESSERA_REQUIRE_REALDATA(folder, "pcl-grabber");
  FrameSource source;
  source.format = RecordingFormat::kGrabber;
  source.root = folder;
  source.intrinsics = Intrinsics{640, 480, 525.0, 525.0, 320.0, 240.0};
  FrameEntry from_tiff, from_pcd;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with("_depth.tiff")) from_tiff.depth = name;
    if (name.ends_with(".pcd")) from_pcd.cloud = name;
  }
  CheckFrameFiles(source, from_pcd);
  const cv::Mat tiff = LoadFrame(source, from_tiff).depth;
  const cv::Mat pcd = LoadFrame(source, from_pcd).depth;
  ASSERT_EQ(pcd.size(), tiff.size());
  int both = 0;
  double worst = 0.0;
  for (int v = 0; v < tiff.rows; ++v) {
    for (int u = 0; u < tiff.cols; ++u) {
      const float a = tiff.at<float>(v, u), b = pcd.at<float>(v, u);
      if (std::isnan(a) || std::isnan(b)) continue;
      worst = std::max(worst, static_cast<double>(std::abs(a - b)));
      ++both;
    }
  }
  EXPECT_GT(both, 100000);
  EXPECT_LT(worst, 0.001);
}

TEST(LoadFrame, CropsAreNotFrames) {
  FrameSource source;
  source.format = RecordingFormat::kSrl;
  source.frames_are_crops = true;
  EXPECT_THROW(LoadFrame(source, FrameEntry{}), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
