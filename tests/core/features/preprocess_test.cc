#include "core/features/preprocess.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tessera {
namespace {

PointCloud Cloud(const std::vector<std::array<float, 3>>& points, bool colour = true) {
  PointCloud cloud;
  for (size_t i = 0; i < points.size(); ++i) {
    cloud.xyz.insert(cloud.xyz.end(), points[i].begin(), points[i].end());
    if (colour) {
      const auto c = static_cast<uint8_t>(i);
      cloud.rgb.insert(cloud.rgb.end(), {c, c, c});
    }
  }
  cloud.width = static_cast<int>(points.size());
  cloud.height = 1;
  return cloud;
}

TEST(Preprocess, ScaleToHeightStretchesZOnly) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PointCloud scaled = ScaleToHeight(
      Cloud({{0.1f, -0.2f, 0.0f}, {0.3f, 0.1f, 0.8f}, {nan, nan, nan}, {0, 0, 1.6f}}));
  EXPECT_FLOAT_EQ(scaled.xyz[0], 0.1f);
  EXPECT_FLOAT_EQ(scaled.xyz[1], -0.2f);
  EXPECT_FLOAT_EQ(scaled.xyz[2], 0.0f);
  EXPECT_FLOAT_EQ(scaled.xyz[5], 0.9f);   // 0.8 * 1.8 / 1.6
  EXPECT_FLOAT_EQ(scaled.xyz[11], 1.8f);  // the highest point lands at 1.8 m
  EXPECT_TRUE(std::isnan(scaled.xyz[8]));
  EXPECT_EQ(scaled.rgb, Cloud({{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}).rgb);
  const PointCloud flat = ScaleToHeight(Cloud({{0, 0, 0}, {1, 1, 0}}));
  EXPECT_EQ(flat.xyz, Cloud({{0, 0, 0}, {1, 1, 0}}).xyz);  // nothing above the floor: unchanged
  EXPECT_THROW(ScaleToHeight(flat, 0.0), std::invalid_argument);
}

TEST(Preprocess, CropToBoxKeepsTheClosedBoxWithColours) {
  TessellationOptions options;  // faces exact in float: x, y at ±0.25, z at 0 and 1.5
  options.box_width = 0.5;
  options.box_depth = 0.5;
  options.box_height = 1.5;
  const PointCloud cropped = CropToBox(Cloud({{0.25f, 0.25f, 1.5f},  // on three outer faces: kept
                                              {0.26f, 0.0f, 1.0f},   // beyond D/2 in x
                                              {0.0f, 0.26f, 1.0f},   // beyond W/2 in y
                                              {0.0f, 0.0f, -0.01f},  // below the floor
                                              {0.0f, 0.0f, 1.51f},   // above H
                                              {-0.25f, -0.25f, 0.0f}}),  // the other corner: kept
                                       options);
  ASSERT_EQ(cropped.size(), 2u);
  EXPECT_FLOAT_EQ(cropped.xyz[3], -0.25f);
  EXPECT_EQ(cropped.rgb, (std::vector<uint8_t>{0, 0, 0, 5, 5, 5}));
}

// 0.3f is 0.30000001 and 1.8f is 1.79999995: inside or not as doubles, as the voxels see them.
TEST(Preprocess, CropToBoxComparesAsDoublesLikeTheVoxels) {
  const PointCloud cropped =
      CropToBox(Cloud({{0.3f, 0.0f, 1.0f}, {-0.3f, 0.0f, 1.0f}, {0.0f, 0.29999998f, 1.8f}}), {});
  ASSERT_EQ(cropped.size(), 1u);
  EXPECT_FLOAT_EQ(cropped.xyz[1], 0.29999998f);
  EXPECT_EQ(FloatAtMost(0.25), 0.25f);
  EXPECT_LT(static_cast<double>(FloatAtMost(0.3)), 0.3);
  EXPECT_GT(static_cast<double>(std::nextafter(FloatAtMost(0.3), 1.0f)), 0.3);
}

TEST(Preprocess, VoxelFilterDropsVoxelsSparseInThirtyPercentOrMore) {
  const std::vector<bool> keep = InformativeVoxels({0, 2, 3, 4, 10}, 10);
  EXPECT_EQ(keep, (std::vector<bool>{true, true, false, false, false}));
  EXPECT_EQ(InformativeVoxels({5}, 10, 0.6), std::vector<bool>{true});
  EXPECT_THROW(InformativeVoxels({0}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tessera
