#pragma once

// Internal to core (core/features and the classifier): what ComputeFeatureRow shares with
// ComputeFeaturesOfPoints, so that a row computes every voxel with the very same arithmetic
// (bit-identical values) while converting the colours once per cloud instead of once per voxel,
// taking the medians from presorted coordinates instead of selecting them per voxel, and reusing
// its buffers.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/features/voxel_features.h"

namespace tessera::detail {

// The colour values of a point that f13-f30 average: R, G, B, H, S, V, Y', Cb, Cr.
using Colour = std::array<double, 9>;
Colour ConvertColour(const uint8_t* rgb);
// Into `colours`, one per point (none for a cloud without colour).
void ConvertColours(const PointCloud& cloud, std::vector<Colour>& colours);

// The points of one voxel and what a caller may have prepared for them.
struct VoxelPoints {
  std::span<const uint32_t> indices;  // into the cloud, ascending
  const Colour* colours = nullptr;    // per point of the cloud (ConvertColours), or converted here
  // The voxel's x, y and z coordinates, each ascending (empty: the medians are selected here).
  std::array<std::span<const float>, 3> sorted{};
};

// Buffers of one voxel, kept between voxels so that no voxel allocates.
struct VoxelScratch {
  std::vector<Eigen::Vector3d> points;  // centred on the voxel
  std::vector<double> values;           // one coordinate, for a median
  std::vector<Colour> colours;
};

// f3-f5 and f9 from a voxel's scatter matrix Σ (x − x̄)(x − x̄)ᵀ of n points, into f[2..4] and
// f[8]; the classifier's masked features (core/classifier) call it too, so both give the same
// doubles.
void EigenFeatures(const Eigen::Matrix3d& scatter, double n, double* f);

// ComputeFeaturesOfPoints.
void FeaturesOfPoints(const PointCloud& cloud, const VoxelPoints& points, int64_t cloud_points,
                      const VoxelBounds& voxel, VoxelScratch& scratch, FeatureVector& f);

}  // namespace tessera::detail
