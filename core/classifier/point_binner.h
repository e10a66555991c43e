#pragma once

// The classifier's preprocessing and binning: which points of a raw crop the III-D crop keeps and
// which of a model's voxels each falls in, without copying the cloud. Not part of the public
// interface.

#include <cstdint>
#include <span>
#include <vector>

#include "core/classifier/masked_features.h"
#include "core/classifier/voxel_lookup.h"
#include "core/features/feature_matrix.h"
#include "core/types/point_cloud.h"

namespace tessera {

// ScaleToHeight's factor for `crop`: the highest finite point goes to options.scale_height; 1
// (which changes no float) when scaling is off or no point is above the floor.
double ScaleFactor(const PointCloud& crop, const PreprocessOptions& options);

class PointBinner {
 public:
  PointBinner() = default;
  PointBinner(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels);

  // Crops the `count` points of `cloud` to the closed B exactly as CropToBox does (z scaled on
  // the fly) and puts each kept point in the voxels that hold it. Reuses its buffers.
  void Bin(const ScaledCloudView& cloud, uint32_t count);

  int64_t kept() const { return kept_; }  // points inside B: the N of f2
  // The points of voxel v (index into the constructor's list), in cloud order.
  std::span<const uint32_t> Points(size_t v) const {
    return {voxels_[v].buffer.data(), voxels_[v].size};
  }

 private:
  struct Run {
    uint32_t set, begin, end;  // a voxel list, and its points run_points_[begin, end)
  };
  struct Runs;  // the runs being laid out by Bin
  void BinOne(Runs& runs, uint32_t i, const ScaledCloudView& cloud) const;
#if defined(__SSE2__)
  struct Lanes;  // the loop's constants
  void BinFour(Runs& runs, uint32_t i, const float* p, const Lanes& lanes) const;
#endif
  void Distribute(std::span<const Run> runs);

  struct VoxelPoints {
    std::vector<uint32_t> buffer;  // size points, then slack for block copies
    uint32_t size = 0;
  };
  static constexpr uint32_t kBlock = 8;

  VoxelLookup lookup_;
  float half_depth_ = 0, half_width_ = 0, top_ = 0;  // B as CropToBox compares it
  // Sized before Bin's loop, which writes them through pointers: a call in the loop (to grow a
  // vector) would make the compiler reload all its constants after it.
  std::vector<uint32_t> run_points_;
  std::vector<Run> runs_;
  std::vector<VoxelPoints> voxels_;
  int64_t kept_ = 0;
};

}  // namespace tessera
