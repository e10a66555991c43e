#include "core/geometry/floor_fit.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/geometry/backprojection.h"

namespace tessera {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The floor's up direction seen from a camera at `pitch` (positive looking down) and `roll`
// (positive with the camera's right side lower).
Eigen::Vector3d UpInCamera(double pitch_deg, double roll_deg) {
  const double p = pitch_deg * kDeg;
  const double r = roll_deg * kDeg;
  return {-std::sin(r) * std::cos(p), -std::cos(r) * std::cos(p), -std::sin(p)};
}

// Points p with normal . p + offset = 0, normal towards the camera.
struct ScenePlane {
  Eigen::Vector3d normal;
  double offset;
};

// An organized 640x480 camera-frame cloud of the nearest plane along every pixel's ray, with
// Gaussian depth noise; rays that meet nothing within 8 m are missing.
PointCloud RenderScene(const std::vector<ScenePlane>& planes, double noise_m, unsigned seed = 5) {
  const Intrinsics k{640, 480, 525.0, 525.0, 319.5, 239.5};
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(0.0));
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double nearest = 8.0;
      for (const ScenePlane& plane : planes) {
        const double along = plane.normal.dot(ray);
        if (along >= -1e-9) continue;  // parallel or facing away
        nearest = std::min(nearest, -plane.offset / along);
      }
      if (nearest < 8.0) depth.at<float>(v, u) = static_cast<float>(nearest + noise(random));
    }
  }
  return BackProject(depth, cv::Mat(), k);
}

ScenePlane Floor(double height, double pitch_deg, double roll_deg) {
  return {UpInCamera(pitch_deg, roll_deg), height};
}

struct Pose {
  double height, pitch, roll;
};

class FloorFitRecovers : public ::testing::TestWithParam<Pose> {};

TEST_P(FloorFitRecovers, HeightPitchAndRoll) {
  const Pose pose = GetParam();
  const PointCloud cloud = RenderScene({Floor(pose.height, pose.pitch, pose.roll)}, 0.005);
  std::string why;
  const auto fit = FitFloor(cloud, FloorFitOptions{}, &why);
  ASSERT_TRUE(fit.has_value()) << why;
  EXPECT_NEAR(fit->height_m, pose.height, 0.01);
  EXPECT_NEAR(fit->pitch_deg, pose.pitch, 0.5);
  EXPECT_NEAR(fit->roll_deg, pose.roll, 0.5);
  EXPECT_GT(fit->inlier_fraction, 0.9);

  // The sensor sits at (0, 0, height), the floor at z = 0, and the optical axis has no yaw.
  const Eigen::Matrix4d& t = fit->camera_to_world;
  EXPECT_NEAR(t(0, 3), 0.0, 1e-12);
  EXPECT_NEAR(t(1, 3), 0.0, 1e-12);
  EXPECT_NEAR(t(2, 3), fit->height_m, 1e-12);
  const Eigen::Matrix3d rotation = t.topLeftCorner<3, 3>();
  EXPECT_NEAR((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(rotation.determinant(), 1.0, 1e-9);
  const Eigen::Vector3d optical_axis = rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(optical_axis.y(), 0.0, 1e-9);
  EXPECT_GT(optical_axis.x(), 0.0);
  const PointCloud world = Transform(cloud, t);
  double worst = 0.0;
  for (size_t i = 0; i < world.size(); ++i) {
    if (std::isfinite(world.xyz[3 * i + 2]))
      worst = std::max(worst, std::abs(static_cast<double>(world.xyz[3 * i + 2])));
  }
  EXPECT_LT(worst, 0.05);  // noise of 5 mm in depth, far points included
}

INSTANTIATE_TEST_SUITE_P(Poses, FloorFitRecovers,
                         ::testing::Values(Pose{1.2, 15.0, 0.0}, Pose{0.8, 5.0, -4.0},
                                           Pose{2.5, 30.0, 8.0}, Pose{1.5, 40.0, -10.0},
                                           Pose{1.0, -3.0, 2.0}));

TEST(FloorFit, IsDeterministic) {
  const PointCloud cloud = RenderScene({Floor(1.3, 20.0, 3.0)}, 0.01);
  const auto a = FitFloor(cloud, FloorFitOptions{}, nullptr);
  const auto b = FitFloor(cloud, FloorFitOptions{}, nullptr);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->camera_to_world, b->camera_to_world);
}

TEST(FloorFit, SkipsALargerWallForTheFloor) {
  const ScenePlane floor = Floor(1.2, 10.0, 0.0);
  // A wall 3 m ahead on the floor, facing the sensor: normal = minus the heading.
  const Eigen::Vector3d up = floor.normal;
  Eigen::Vector3d heading = Eigen::Vector3d::UnitZ() - up.z() * up;
  heading.normalize();
  const PointCloud cloud = RenderScene({floor, {-heading, 3.0}}, 0.005);
  std::string why;
  const auto fit = FitFloor(cloud, FloorFitOptions{}, &why);
  ASSERT_TRUE(fit.has_value()) << why;
  EXPECT_LT(fit->inlier_fraction, 0.5);  // the wall was larger
  EXPECT_NEAR(fit->height_m, 1.2, 0.01);
  EXPECT_NEAR(fit->pitch_deg, 10.0, 0.5);
  EXPECT_NEAR(fit->roll_deg, 0.0, 0.5);
}

TEST(FloorFit, RefusesAWallOnly) {
  const PointCloud cloud = RenderScene({{Eigen::Vector3d(0.0, 0.0, -1.0), 3.0}}, 0.005);
  std::string why;
  EXPECT_FALSE(FitFloor(cloud, FloorFitOptions{}, &why).has_value());
  EXPECT_NE(why.find("tilted"), std::string::npos) << why;
}

TEST(FloorFit, RefusesAnEmptyCloud) {
  PointCloud cloud;
  cloud.width = 4;
  cloud.height = 2;
  cloud.xyz.assign(24, std::numeric_limits<float>::quiet_NaN());
  std::string why;
  EXPECT_FALSE(FitFloor(cloud, FloorFitOptions{}, &why).has_value());
  EXPECT_NE(why.find("too few"), std::string::npos) << why;
  EXPECT_FALSE(FitFloor(PointCloud{}, FloorFitOptions{}, &why).has_value());
}

TEST(FloorFit, RefusesAnImplausibleHeight) {
  const PointCloud cloud = RenderScene({Floor(4.0, 40.0, 0.0)}, 0.005);
  std::string why;
  EXPECT_FALSE(FitFloor(cloud, FloorFitOptions{}, &why).has_value());
  EXPECT_NE(why.find("above it"), std::string::npos) << why;
}

}  // namespace
}  // namespace tessera
