#pragma once

// The classifier's preprocessing and binning: which points of a raw crop the III-D crop keeps,
// which list of a model's voxels each falls in, and where it lies on the grid of the exact sums,
// without copying the cloud. Not part of the public interface.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/classifier/voxel_lookup.h"
#include "core/features/feature_matrix.h"
#include "core/types/point_cloud.h"

namespace tessera {

// A raw crop seen through the III-D z scaling, without copying it: z is scaled on access exactly
// as ScaleToHeight stores it (a factor of 1 leaves every float as it is).
struct ScaledCloudView {
  const float* xyz = nullptr;
  const uint8_t* rgb = nullptr;  // nullptr when the cloud has no colour
  double z_factor = 1.0;

  float ScaledZ(float z) const { return static_cast<float>(static_cast<double>(z) * z_factor); }
};

// ScaleToHeight's factor for `crop`: the highest finite point goes to options.scale_height; 1
// (which changes no float) when scaling is off or no point is above the floor.
double ScaleFactor(const PointCloud& crop, const PreprocessOptions& options);

class PointBinner {
 public:
  PointBinner() = default;
  PointBinner(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels);

  // Crops the `count` points of `cloud` to the closed B exactly as CropToBox does (z scaled on
  // the fly), and gives each point its voxel list (0 for a point the crop drops) and its grid
  // coordinates (detail::GridCoordinate of its float coordinates). Reuses its buffers.
  void Bin(const ScaledCloudView& cloud, uint32_t count);

  int64_t kept() const { return kept_; }  // points inside B: the N of f2
  std::span<const uint32_t> sets() const { return {sets_.data(), count_}; }
  // Per axis, each point's grid coordinate; only those of kept points mean anything.
  const std::array<std::vector<int32_t>, 3>& grid() const { return grid_; }
  const VoxelLookup& lookup() const { return lookup_; }
  // The largest |grid coordinate| a kept point can have.
  int64_t grid_limit() const { return grid_limit_; }

 private:
  void BinOne(uint32_t i, const ScaledCloudView& cloud);
#if defined(__SSE2__)
  struct Lanes;                                                       // the loop's constants
  int BinFour(uint32_t i, const float* p, const Lanes& lanes) const;  // gives the kept count
#endif

  VoxelLookup lookup_;
  float half_depth_ = 0, half_width_ = 0, top_ = 0;  // B as CropToBox compares it
  int64_t grid_limit_ = 0;
  std::vector<uint32_t> sets_;
  std::array<std::vector<int32_t>, 3> grid_;
  uint32_t count_ = 0;
  int64_t kept_ = 0;
};

}  // namespace tessera
