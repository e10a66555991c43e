#pragma once

// The 30 per-voxel features of Tables I and II of the first seed paper, with docs/design.md's
// definitions (see docs/features.md for every formula as implemented).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/types/point_cloud.h"
#include "core/types/voxel_bounds.h"

namespace tessera {

constexpr int kFeatureCount = 30;
// A voxel has features only with at least this many points (paper, Sec. III-D).
constexpr int kMinVoxelPoints = 4;
// The longest voxel side the features take (metres): the points must stay within 1 km of its
// centre on the 2^-20 m grid of the sums (docs/features.md, Exact sums).
constexpr double kMaxVoxelSide = 2000.0;

// Feature i + 1 of the paper (f1 ... f30) is element i. A missing value is quiet NaN: every
// feature of a voxel with fewer than kMinVoxelPoints points, the colour features of a cloud
// without colour, and a ratio whose denominator is 0 (e.g. f3-f5 when all points coincide).
using FeatureVector = std::array<double, kFeatureCount>;

// Name and description of each feature, in table order, for output and docs.
struct FeatureInfo {
  const char* name;         // short, snake_case, e.g. "sphericity"
  const char* description;  // one line
};
const std::array<FeatureInfo, kFeatureCount>& FeatureTable();

// Points with finite x, y, z: the N of f2 when the whole cloud is the person crop.
int64_t CountFinitePoints(const PointCloud& cloud);

// Indices of the finite points inside `voxel`.
std::vector<uint32_t> PointsInVoxel(const PointCloud& cloud, const VoxelBounds& voxel);

// The features of the points `indices` of `cloud` (all inside `voxel`, which only gives the
// centre the coordinates are taken relative to). `cloud_points` is the N of f2. Lets a caller
// gather the points of many voxels in one pass and share them.
FeatureVector ComputeFeaturesOfPoints(const PointCloud& cloud, std::span<const uint32_t> indices,
                                      int64_t cloud_points, const VoxelBounds& voxel);

// The features of the voxel on the cloud as given (N = CountFinitePoints(cloud)).
FeatureVector ComputeVoxelFeatures(const PointCloud& cloud, const VoxelBounds& voxel);

// Colour conversions of docs/design.md (Conventions), exposed for tests: H in degrees [0, 360)
// (0 for greys), S and V in [0, 1]; Y'CbCr BT.601 full range with the 128 offset.
std::array<double, 3> RgbToHsv(double r, double g, double b);
std::array<double, 3> RgbToYCbCr(double r, double g, double b);

}  // namespace tessera
