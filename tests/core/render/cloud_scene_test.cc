#include "core/render/cloud_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tessera {
namespace {

// Where a world point lands in normalised device coordinates ([-1, 1]², y up).
Eigen::Vector3f Ndc(const OrbitCamera& camera, const Eigen::Vector3f& world, float aspect = 1.0f) {
  const Eigen::Vector4f clip = camera.Projection(aspect) * camera.View() *
                               Eigen::Vector4f(world.x(), world.y(), world.z(), 1);
  return clip.head<3>() / clip.w();
}

TEST(OrbitCamera, TheTargetIsInTheMiddleOfTheView) {
  OrbitCamera camera;
  camera.target = {3.0f, -1.0f, 0.8f};
  camera.yaw_deg = 200.0f;
  camera.pitch_deg = 35.0f;
  const Eigen::Vector3f ndc = Ndc(camera, camera.target);
  EXPECT_NEAR(ndc.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(ndc.y(), 0.0f, 1e-5f);
  EXPECT_GT(ndc.z(), -1.0f);
  EXPECT_LT(ndc.z(), 1.0f);
  EXPECT_NEAR((camera.Eye() - camera.target).norm(), camera.distance_m, 1e-5f);
}

TEST(OrbitCamera, SeenFromTheSensorLeftIsLeftAndUpIsUp) {
  OrbitCamera camera;  // yaw 180: from -x, looking forward along +x
  camera.pitch_deg = 0.0f;
  const Eigen::Vector3f left = Ndc(camera, camera.target + Eigen::Vector3f(0, 0.5f, 0));
  const Eigen::Vector3f up = Ndc(camera, camera.target + Eigen::Vector3f(0, 0, 0.5f));
  const Eigen::Vector3f far = Ndc(camera, camera.target + Eigen::Vector3f(1.0f, 0, 0));
  EXPECT_LT(left.x(), -0.05f);  // world y (left) is on the screen's left
  EXPECT_NEAR(left.y(), 0.0f, 1e-5f);
  EXPECT_GT(up.y(), 0.05f);
  EXPECT_GT(far.z(), Ndc(camera, camera.target).z());  // farther along x is deeper
}

TEST(OrbitCamera, GesturesMoveTheCameraAsTheMouseDoes) {
  OrbitCamera camera;
  camera.Orbit(100.0f, 0.0f);
  EXPECT_NEAR(camera.yaw_deg, 140.0f, 1e-4f);
  camera.Orbit(0.0f, 1000.0f);
  EXPECT_FLOAT_EQ(camera.pitch_deg, 89.0f);  // never over the top, where up would flip
  camera.Zoom(1.0f);
  EXPECT_NEAR(camera.distance_m, 3.6f, 1e-5f);
  camera.Zoom(-1000.0f);
  EXPECT_FLOAT_EQ(camera.distance_m, 100.0f);

  OrbitCamera pan;
  pan.pitch_deg = 0.0f;
  const Eigen::Vector3f before = pan.target;
  pan.Pan(100.0f, 0.0f, 800);  // dragging right moves the scene right: the target goes left
  const Eigen::Vector3f moved = pan.target - before;
  EXPECT_NEAR(moved.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(moved.z(), 0.0f, 1e-5f);
  // 100 of 800 pixels at 4 m with a 50° field: 2 · 4 · tan 25° / 8 m.
  EXPECT_NEAR(moved.y(), 2.0f * 4.0f * std::tan(25.0f * 3.14159265f / 180.0f) / 8.0f, 1e-4f);
}

PointCloud Cloud(std::vector<float> xyz, std::vector<uint8_t> rgb = {}) {
  PointCloud c;
  c.xyz = std::move(xyz);
  c.rgb = std::move(rgb);
  c.width = static_cast<int>(c.size());
  c.height = 1;
  return c;
}

TEST(FitCamera, LooksAtTheMedianFromBehindTheSensor) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PointCloud world = Cloud({3, 1, 0.5f, 3, 1, 1.5f, nan, nan, nan, 40, 1, 0.1f});
  const OrbitCamera camera = FitCamera(world);
  EXPECT_FLOAT_EQ(camera.target.x(), 3.0f);
  EXPECT_FLOAT_EQ(camera.target.y(), 1.0f);
  // The eye is on the far side of the sensor from the target, so the sensor's view is kept.
  EXPECT_LT(camera.Eye().head<2>().dot(camera.target.head<2>()), 0.0f);
  const OrbitCamera crop = FitCamera(Cloud({0.1f, 0, 1, -0.1f, 0, 0.2f}));
  EXPECT_FLOAT_EQ(crop.yaw_deg, 180.0f);
}

TEST(FinitePoints, KeepsTheFinitePointsAndWhereTheyCameFrom) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PointCloud cloud =
      Cloud({nan, nan, nan, 1, 2, 3, 4, 5, nan, 6, 7, 8}, std::vector<uint8_t>(12, 9));
  std::vector<int32_t> kept;
  const PointCloud finite = FinitePoints(cloud, &kept);
  EXPECT_EQ(finite.xyz, (std::vector<float>{1, 2, 3, 6, 7, 8}));
  EXPECT_EQ(finite.rgb.size(), 6u);
  EXPECT_EQ(kept, (std::vector<int32_t>{1, 3}));
}

TEST(PointColours, ByRgbHeightAndPerson) {
  const PointCloud cloud = Cloud({0, 0, 0, 0, 0, 2.5f, 0, 0, 1}, {1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_EQ(PointColours(cloud, CloudColouring::kRgb), cloud.rgb);
  const auto height = PointColours(cloud, CloudColouring::kHeight);
  EXPECT_LT(height[0], height[3]);  // red grows with height
  EXPECT_GT(height[2], height[5]);  // blue fades
  const auto person =
      PointColours(cloud, CloudColouring::kPerson, {-1, 0, 7}, {cv::Scalar(255, 0, 10)});
  EXPECT_EQ(person[3], 255);
  EXPECT_EQ(person[5], 10);
  EXPECT_EQ(person[0], person[6]);  // no person and an unknown one: the same dim grey
  EXPECT_LT(person[0], 100);
  const auto grey = PointColours(Cloud({0, 0, 0}), CloudColouring::kRgb);
  EXPECT_EQ(grey[0], grey[1]);
}

TEST(FloorGrid, LinesEveryStepAndTheAxes) {
  const LineSet grid = FloorGrid(0, 4, -2, 2, 1.0f);
  EXPECT_EQ(grid.segments(), 5u + 5u + 2u);
  EXPECT_EQ(grid.rgb.size(), grid.xyz.size());
  for (size_t i = 2; i < grid.xyz.size(); i += 3) EXPECT_LE(grid.xyz[i], 0.001f);
  const LineSet around = FloorGridFor(Cloud({-0.3f, 0, 1, 0.3f, 0.2f, 0}));
  float min_x = 0;
  for (size_t i = 0; i < around.xyz.size(); i += 3) min_x = std::min(min_x, around.xyz[i]);
  EXPECT_LE(min_x, -0.3f);  // a crop around the origin is on the grid, not behind it
}

TEST(ParentVolumeEdges, TwelveEdgesOfBTurnedToTheLineOfSight) {
  const float bearing = 3.14159265f / 2.0f;  // a person to the sensor's left, on the y axis
  const LineSet b = ParentVolumeEdges({0, 3}, bearing, 1.7f, 0.6f, 0.4f, cv::Scalar(255, 255, 0));
  ASSERT_EQ(b.segments(), 12u);
  float min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9, max_z = 0;
  for (size_t i = 0; i < b.xyz.size(); i += 3) {
    min_x = std::min(min_x, b.xyz[i]);
    max_x = std::max(max_x, b.xyz[i]);
    min_y = std::min(min_y, b.xyz[i + 1]);
    max_y = std::max(max_y, b.xyz[i + 1]);
    max_z = std::max(max_z, b.xyz[i + 2]);
  }
  // The depth (0.6 m) lies along the line of sight, here world y; the width across it, world x.
  EXPECT_NEAR(max_y - min_y, 0.6f, 1e-5f);
  EXPECT_NEAR(max_x - min_x, 0.4f, 1e-5f);
  EXPECT_NEAR(0.5f * (min_y + max_y), 3.0f, 1e-5f);
  EXPECT_FLOAT_EQ(max_z, 1.7f);
}

TEST(BoxEdges, TwelveEdgesOnTheBoxesFaces) {
  const LineSet box = BoxEdges({-0.1f, 0.2f, 1.0f}, {0.1f, 0.5f, 1.3f}, cv::Scalar(1, 2, 3));
  ASSERT_EQ(box.segments(), 12u);
  for (size_t i = 0; i < box.xyz.size(); i += 3) {
    EXPECT_TRUE(std::abs(std::abs(box.xyz[i]) - 0.1f) < 1e-6f);
    EXPECT_TRUE(std::abs(box.xyz[i + 1] - 0.2f) < 1e-6f || std::abs(box.xyz[i + 1] - 0.5f) < 1e-6f);
    EXPECT_TRUE(std::abs(box.xyz[i + 2] - 1.0f) < 1e-6f || std::abs(box.xyz[i + 2] - 1.3f) < 1e-6f);
  }
  EXPECT_EQ(box.rgb[2], 3);
}

}  // namespace
}  // namespace tessera
