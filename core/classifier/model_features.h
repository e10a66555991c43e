#pragma once

// The features a model's stumps read, on the voxels they read them from, for a raw crop: what
// Preprocess + ComputeFeaturesOfPoints give on the training side, the same doubles, without
// their copies and without the features no stump reads. Not part of the public interface.
//
// One pass over the cloud finds the z scaling factor; one crops it (in the same float
// comparisons as CropToBox, on z scaled on the fly), gives each point the list of the used
// voxels holding it and its grid coordinates (point_binner.h); each list then sums its points
// (list_sums.h), and each voxel adds up the sums of the lists holding it. The sums are exact
// integers (core/features/voxel_moments.h), so a voxel's sums equal the training side's summed
// point by point. Only f7 and f8 need a voxel's points themselves (its lists' points).

#include <cstdint>
#include <span>
#include <vector>

#include "core/classifier/list_sums.h"
#include "core/classifier/point_binner.h"
#include "core/features/voxel_moments.h"

namespace tessera {

class ModelFeatures {
 public:
  ModelFeatures() = default;
  // masks[v] holds the features wanted of voxels[v]; a voxel with fewer than `min_points`
  // points has every feature missing.
  ModelFeatures(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels,
                std::vector<FeatureMask> masks, int min_points);

  // values[v * kFeatureCount + f] is feature f of voxel v when masks[v] asks for it (NaN when
  // missing); the others are NaN or left as they are.
  void Compute(const ScaledCloudView& cloud, uint32_t count, std::span<double> values);

 private:
  void SumVoxels(uint32_t groups);
  // f7 and f8 of pointed voxel k, from its points.
  void PointFeatures(size_t k, const detail::VoxelMoments& m, double* f);

  PointBinner binner_;
  ListSummer summer_;
  std::vector<FeatureMask> masks_;
  std::vector<detail::GridPoint> centres_;
  std::vector<uint32_t> groups_;  // per voxel, the sums its features need (SumGroupsOf)
  uint32_t model_groups_ = 0;     // the union of groups_
  int min_points_ = 0;
  std::vector<detail::VoxelMoments> moments_;
  // The voxels reading f7 or f8, and for each the lists holding it (those of pointed_[k] are
  // pointed_lists_[pointed_begin_[k] ...]).
  std::vector<uint32_t> pointed_, pointed_begin_, pointed_lists_;
  std::vector<detail::GridPoint> points_;
  std::vector<int64_t> median_buffer_;
};

}  // namespace tessera
