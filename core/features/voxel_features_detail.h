#pragma once

// Internal to core (core/features and the classifier): what ComputeFeatureRow shares with
// ComputeFeaturesOfPoints, so that a row computes every voxel with the very same arithmetic
// (bit-identical values): the grid, the voxel centre and bound, the eigenvalue features, and the
// definition itself for voxels that are no grid.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/features/voxel_features.h"
#include "core/features/voxel_moments.h"

namespace tessera::detail {

// Into `grid`, each point's coordinates on the grid (GridCoordinate), one per point.
void GridCoordinates(const PointCloud& cloud, std::vector<GridPoint>& grid);

// The points of one voxel and what a caller may have prepared for them.
struct VoxelPoints {
  std::span<const uint32_t> indices;  // into the cloud, ascending
  const GridPoint* grid = nullptr;    // per point of the cloud (GridCoordinates), or made here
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
// The largest distance from the centre, in grid units, that a point inside the voxel can have.
int64_t GridBound(const VoxelBounds& voxel);

// ComputeFeaturesOfPoints.
void FeaturesOfPoints(const PointCloud& cloud, const VoxelPoints& points, int64_t cloud_points,
                      const VoxelBounds& voxel, VoxelScratch& scratch, FeatureVector& f);

}  // namespace tessera::detail
