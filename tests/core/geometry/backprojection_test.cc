#include "core/geometry/backprojection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>

namespace tessera {
namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

Intrinsics SmallIntrinsics() { return Intrinsics{4, 3, 2.0, 3.0, 1.5, 1.0}; }

const float* PointAt(const PointCloud& cloud, int u, int v) {
  return &cloud.xyz[3 * static_cast<size_t>(v * cloud.width + u)];
}

TEST(BackProject, FollowsThePixelConvention) {
  cv::Mat depth(3, 4, CV_32FC1, cv::Scalar(2.0));
  depth.at<float>(2, 3) = 4.0f;
  const PointCloud cloud = BackProject(depth, cv::Mat(), SmallIntrinsics());
  ASSERT_EQ(cloud.width, 4);
  ASSERT_EQ(cloud.height, 3);
  ASSERT_EQ(cloud.size(), 12u);
  EXPECT_FALSE(cloud.HasColour());
  // x = (u - cx) z / fx, y = (v - cy) z / fy
  const float* p = PointAt(cloud, 0, 0);
  EXPECT_FLOAT_EQ(p[0], -1.5f);
  EXPECT_FLOAT_EQ(p[1], -2.0f / 3.0f);
  EXPECT_FLOAT_EQ(p[2], 2.0f);
  p = PointAt(cloud, 3, 2);
  EXPECT_FLOAT_EQ(p[0], 3.0f);
  EXPECT_FLOAT_EQ(p[1], 4.0f / 3.0f);
  EXPECT_FLOAT_EQ(p[2], 4.0f);
}

TEST(BackProject, MissingDepthNeverBecomesTheOrigin) {
  cv::Mat depth(3, 4, CV_32FC1, cv::Scalar(1.0));
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(0, 1) = kNan;
  depth.at<float>(0, 2) = -1.0f;
  depth.at<float>(0, 3) = std::numeric_limits<float>::infinity();
  const PointCloud cloud = BackProject(depth, cv::Mat(), SmallIntrinsics());
  for (int u = 0; u < 4; ++u) {
    const float* p = PointAt(cloud, u, 0);
    EXPECT_TRUE(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2])) << "u = " << u;
  }
  for (size_t i = 0; i < cloud.size(); ++i) {
    const float* p = &cloud.xyz[3 * i];
    EXPECT_FALSE(p[0] == 0.0f && p[1] == 0.0f && p[2] == 0.0f) << "point " << i;
  }
}

TEST(BackProject, CopiesColourAndRoundTripsThroughDepthOfOrganizedCloud) {
  cv::Mat depth(3, 4, CV_32FC1);
  cv::Mat rgb(3, 4, CV_8UC3);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      depth.at<float>(v, u) = 0.5f + 0.25f * static_cast<float>(u + 4 * v);
      rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(u), static_cast<uint8_t>(v), 200);
    }
  }
  depth.at<float>(1, 1) = 0.0f;
  const PointCloud cloud = BackProject(depth, rgb, SmallIntrinsics());
  ASSERT_TRUE(cloud.HasColour());
  EXPECT_EQ(cloud.rgb[3 * 5 + 0], 1);  // pixel (1, 1): R G B as given
  EXPECT_EQ(cloud.rgb[3 * 5 + 1], 1);
  EXPECT_EQ(cloud.rgb[3 * 5 + 2], 200);
  const cv::Mat back = DepthOfOrganizedCloud(cloud);
  ASSERT_EQ(back.type(), CV_32FC1);
  for (int v = 0; v < 3; ++v) {
    for (int u = 0; u < 4; ++u) {
      if (u == 1 && v == 1) {
        EXPECT_TRUE(std::isnan(back.at<float>(v, u)));
      } else {
        EXPECT_EQ(back.at<float>(v, u), depth.at<float>(v, u));
      }
    }
  }
  const cv::Mat colours = RgbOfOrganizedCloud(cloud);
  ASSERT_EQ(colours.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(colours, rgb, cv::NORM_INF), 0.0);
  EXPECT_TRUE(RgbOfOrganizedCloud(BackProject(depth, cv::Mat(), SmallIntrinsics())).empty());
}

TEST(BackProject, RejectsWrongTypes) {
  const cv::Mat depth16(3, 4, CV_16UC1, cv::Scalar(1000));
  EXPECT_THROW(BackProject(depth16, cv::Mat(), SmallIntrinsics()), std::invalid_argument);
  const cv::Mat depth(3, 4, CV_32FC1, cv::Scalar(1.0));
  const cv::Mat small_rgb(2, 2, CV_8UC3);
  EXPECT_THROW(BackProject(depth, small_rgb, SmallIntrinsics()), std::invalid_argument);
  EXPECT_THROW(BackProject(depth, cv::Mat(), Intrinsics{}), std::invalid_argument);
}

TEST(EstimateIntrinsics, RecoversTheIntrinsicsOfABackProjectedImage) {
  const Intrinsics truth{64, 48, 52.5, 53.0, 31.7, 24.2};
  cv::Mat depth(48, 64, CV_32FC1);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> range(0.5f, 4.0f);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 64; ++u) depth.at<float>(v, u) = (u + v) % 7 == 0 ? 0.0f : range(random);
  }
  const auto estimate = EstimateIntrinsics(BackProject(depth, cv::Mat(), truth));
  ASSERT_TRUE(estimate.has_value());
  EXPECT_EQ(estimate->width, 64);
  EXPECT_EQ(estimate->height, 48);
  EXPECT_NEAR(estimate->fx, truth.fx, 1e-3);
  EXPECT_NEAR(estimate->fy, truth.fy, 1e-3);
  EXPECT_NEAR(estimate->cx, truth.cx, 1e-3);
  EXPECT_NEAR(estimate->cy, truth.cy, 1e-3);
}

TEST(EstimateIntrinsics, RefusesACloudThatIsNoPinholeImage) {
  PointCloud cloud;
  cloud.width = 20;
  cloud.height = 10;
  std::mt19937 random(3);
  std::uniform_real_distribution<float> coordinate(-2.0f, 2.0f);
  for (int i = 0; i < 200; ++i) {
    cloud.xyz.insert(cloud.xyz.end(), {coordinate(random), coordinate(random), 3.0f});
  }
  EXPECT_FALSE(EstimateIntrinsics(cloud).has_value());
  PointCloud empty;
  empty.width = 2;
  empty.height = 2;
  empty.xyz.assign(12, kNan);
  EXPECT_FALSE(EstimateIntrinsics(empty).has_value());
}

TEST(Transform, MovesFinitePointsAndKeepsNanPoints) {
  PointCloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.xyz = {1.0f, 2.0f, 3.0f, kNan, kNan, kNan};
  cloud.rgb = {1, 2, 3, 4, 5, 6};
  Eigen::Matrix4d transform = Eigen::Matrix4d::Identity();
  transform.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).matrix();
  transform.topRightCorner<3, 1>() = Eigen::Vector3d(10.0, 0.0, -1.0);
  const PointCloud moved = Transform(cloud, transform);
  EXPECT_NEAR(moved.xyz[0], 10.0 - 2.0, 1e-6);
  EXPECT_NEAR(moved.xyz[1], 1.0, 1e-6);
  EXPECT_NEAR(moved.xyz[2], 2.0, 1e-6);
  EXPECT_TRUE(std::isnan(moved.xyz[3]) && std::isnan(moved.xyz[4]) && std::isnan(moved.xyz[5]));
  EXPECT_EQ(moved.rgb, cloud.rgb);
  EXPECT_EQ(moved.width, 2);
  EXPECT_EQ(moved.height, 1);
}

}  // namespace
}  // namespace tessera
