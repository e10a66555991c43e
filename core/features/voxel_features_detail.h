#pragma once

// Internal to core (core/features and the classifier): what ComputeFeatureRow shares with
// ComputeFeaturesOfPoints, so that a row computes every voxel with the very same arithmetic
// (bit-identical values) while encoding the colours and putting the coordinates on the grid once
// per cloud instead of once per voxel, taking the medians from presorted coordinates instead of
// selecting them per voxel, and reusing its buffers.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/features/voxel_features.h"
#include "core/features/voxel_moments.h"

namespace tessera::detail {

// Into `codes`, one per point (none for a cloud without colour).
void EncodeColours(const PointCloud& cloud, std::vector<ColourCode>& codes);
// Into `grid`, each point's coordinates on the grid (GridCoordinate), one per point.
void GridCoordinates(const PointCloud& cloud, std::vector<GridPoint>& grid);

// The points of one voxel and what a caller may have prepared for them.
struct VoxelPoints {
  std::span<const uint32_t> indices;  // into the cloud, ascending
  const ColourCode* codes = nullptr;  // per point of the cloud (EncodeColours), or made here
  const GridPoint* grid = nullptr;    // per point of the cloud (GridCoordinates), or made here
  // The voxel's x, y and z coordinates, each ascending (empty: the medians are selected here).
  std::array<std::span<const float>, 3> sorted{};
};

// Buffers of one voxel, kept between voxels so that no voxel allocates.
struct VoxelScratch {
  std::vector<GridPoint> points;  // relative to the voxel centre
  std::vector<int64_t> values;    // one coordinate, for a median
  std::vector<ColourCode> codes;  // the voxel's points', when the caller has none
};

// f3-f5 and f9 from a voxel's scatter matrix Σ (x − x̄)(x − x̄)ᵀ of n points, into f[2..4] and
// f[8].
void EigenFeatures(const Eigen::Matrix3d& scatter, double n, double* f);

// The voxel centre on the grid: the origin of the coordinates f7 and f8 are computed in.
GridPoint GridCentre(const VoxelBounds& voxel);

// ComputeFeaturesOfPoints.
void FeaturesOfPoints(const PointCloud& cloud, const VoxelPoints& points, int64_t cloud_points,
                      const VoxelBounds& voxel, VoxelScratch& scratch, FeatureVector& f);

}  // namespace tessera::detail
