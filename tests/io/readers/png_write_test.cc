#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "io/image/png_file.h"
#include "tests/io/readers/reader_fixtures.h"
#include "tests/support/test_support.h"

namespace tessera {
namespace {

using testing::ExpectInputError;
using testing::TempDir;

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int v = 0; v < a.rows; ++v) {
    if (std::memcmp(a.ptr(v), b.ptr(v), static_cast<size_t>(a.cols) * a.elemSize()) != 0) {
      return false;
    }
  }
  return true;
}

// Noise plus flat areas, so that every filter and match path is exercised.
cv::Mat Sample(int type) {
  cv::Mat m(37, 53, type);
  cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(type == CV_16UC1 ? 65535 : 255));
  m(cv::Rect(5, 5, 20, 10)).setTo(cv::Scalar::all(type == CV_16UC1 ? 4500 : 7));
  return m;
}

TEST(WritePng, RoundTripsEveryTypeAtEveryLevel) {
  TempDir dir;
  for (const int type : {CV_8UC1, CV_8UC3, CV_16UC1}) {
    const cv::Mat image = Sample(type);
    for (const int level : {0, 1, 3, 9}) {
      const auto path = dir / ("t" + std::to_string(type) + "_" + std::to_string(level) + ".png");
      WritePng(path, image, level);
      EXPECT_TRUE(SameBytes(ReadPng(path), image)) << type << " level " << level;
    }
  }
}

TEST(WritePng, ColourIsStoredInTheMatsOrder) {
  TempDir dir;
  const cv::Mat rgb(2, 2, CV_8UC3, cv::Scalar(200, 100, 10));  // R G B
  WritePng(dir / "rgb.png", rgb, 1);
  const cv::Mat bgr = cv::imread((dir / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 100, 200));  // OpenCV reads B G R
}

TEST(WritePng, SixteenBitsKeepTheirValue) {
  TempDir dir;
  cv::Mat depth(1, 3, CV_16UC1);
  depth.at<uint16_t>(0, 0) = 1;
  depth.at<uint16_t>(0, 1) = 4500;
  depth.at<uint16_t>(0, 2) = 65535;
  WritePng(dir / "d.png", depth, 1);
  const cv::Mat back = cv::imread((dir / "d.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(back.at<uint16_t>(0, 1), 4500);
  EXPECT_EQ(back.at<uint16_t>(0, 2), 65535);
}

TEST(WritePng, ErrorsNameTheFile) {
  TempDir dir;
  ExpectInputError([&] { WritePng(dir / "f.png", cv::Mat(2, 2, CV_32FC1), 1); }, "f.png",
                   "cannot write a PNG of OpenCV type");
  ExpectInputError([&] { WritePng(dir / "none" / "x.png", cv::Mat(2, 2, CV_8UC1), 1); }, "x.png",
                   "cannot create");
}

}  // namespace
}  // namespace tessera
