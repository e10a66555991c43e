#pragma once

// The classifier's per-voxel features: only those a model's stumps use. Not part of the public
// interface. Every value is computed with the same operations in the same order as
// ComputeFeaturesOfPoints (core/features/voxel_features.cc), so it is the same double; the
// classifier tests compare them bit for bit.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/types/voxel_bounds.h"

namespace tessera {

// A raw crop seen through the III-D z scaling, without copying it: z is scaled on access exactly
// as ScaleToHeight stores it (a factor of 1 leaves every float as it is).
struct ScaledCloudView {
  const float* xyz = nullptr;
  const uint8_t* rgb = nullptr;  // nullptr when the cloud has no colour
  double z_factor = 1.0;

  double X(uint32_t i) const { return static_cast<double>(xyz[3 * size_t{i}]); }
  double Y(uint32_t i) const { return static_cast<double>(xyz[3 * size_t{i} + 1]); }
  float ScaledZ(float z) const { return static_cast<float>(static_cast<double>(z) * z_factor); }
  double Z(uint32_t i) const { return static_cast<double>(ScaledZ(xyz[3 * size_t{i} + 2])); }
};

// Bit f set: feature f (0-based, f1 is 0) is needed.
using FeatureMask = uint32_t;
constexpr FeatureMask FeatureBit(int feature) { return FeatureMask{1} << feature; }

// The HSV and Y'CbCr values of a cloud's points (indexed like the cloud), each point converted
// once however many voxels hold it, and only the points `marked` (1) by a voxel that needs them.
struct ConvertedColours {
  std::vector<uint8_t> marked;
  std::vector<std::array<double, 3>> hsv, ycbcr;
};

// Reused between calls so that classifying allocates nothing once the buffers have grown.
struct FeatureScratch {
  ConvertedColours converted;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> values;
};

// Writes the features of `mask` into f[0..29] (the others are left as they are) for the points
// `indices` of a voxel; there must be at least kMinVoxelPoints of them. `cloud_points` is the N
// of f2. The HSV and Y'CbCr features read scratch.converted (ConvertMarkedColours).
void ComputeMaskedFeatures(const ScaledCloudView& cloud, std::span<const uint32_t> indices,
                           int64_t cloud_points, const VoxelBounds& voxel, FeatureMask mask,
                           FeatureScratch& scratch, double* f);

}  // namespace tessera
