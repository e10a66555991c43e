#include "core/classifier/model_features.h"

#include <algorithm>
#include <limits>

#include "core/features/voxel_features.h"
#include "core/features/voxel_features_detail.h"

namespace tessera {

ModelFeatures::ModelFeatures(const TessellationOptions& box, const std::vector<VoxelBounds>& voxels,
                             std::vector<FeatureMask> masks, int min_points)
    : binner_(box, voxels), masks_(std::move(masks)), min_points_(min_points) {
  for (const FeatureMask m : masks_) {
    groups_.push_back(SumGroupsOf(m));
    model_groups_ |= groups_.back();
  }
  for (const VoxelBounds& v : voxels) centres_.push_back(detail::GridCentre(v));
  moments_.resize(voxels.size());
  for (size_t v = 0; v < voxels.size(); ++v) {
    if (masks_[v] & detail::kPointFeatureBits) pointed_.push_back(static_cast<uint32_t>(v));
  }
  const VoxelLookup& lookup = binner_.lookup();
  for (const uint32_t v : pointed_) {
    pointed_begin_.push_back(static_cast<uint32_t>(pointed_lists_.size()));
    for (uint32_t list = 1; list < lookup.set_count(); ++list) {
      const std::span<const uint32_t> holding = lookup.Voxels(list);
      if (std::binary_search(holding.begin(), holding.end(), v)) pointed_lists_.push_back(list);
    }
  }
  pointed_begin_.push_back(static_cast<uint32_t>(pointed_lists_.size()));
}

void ModelFeatures::Compute(const ScaledCloudView& cloud, uint32_t count,
                            std::span<double> values) {
  binner_.Bin(cloud, count);
  const uint32_t groups =
      cloud.rgb != nullptr ? model_groups_ : model_groups_ & (kGeometrySums | kExtentSums);
  summer_.Sum(binner_, cloud.rgb, groups);
  SumVoxels(groups);
  size_t pointed = 0;
  for (size_t v = 0; v < masks_.size(); ++v) {
    double* f = &values[v * size_t{kFeatureCount}];
    std::fill(f, f + kFeatureCount, std::numeric_limits<double>::quiet_NaN());
    const bool has_points = pointed < pointed_.size() && pointed_[pointed] == v;
    if (has_points) ++pointed;
    const detail::VoxelMoments& m = moments_[v];
    if (m.n < min_points_) continue;
    detail::FeaturesFromMoments(m, binner_.kept(), cloud.rgb != nullptr, masks_[v], f);
    if (has_points) PointFeatures(pointed - 1, m, f);
  }
}

void ModelFeatures::PointFeatures(size_t k, const detail::VoxelMoments& m, double* f) {
  const uint32_t v = pointed_[k];
  const detail::GridPoint& c = centres_[v];
  points_.clear();
  for (uint32_t l = pointed_begin_[k]; l < pointed_begin_[k + 1]; ++l) {
    const uint32_t list = pointed_lists_[l];
    const std::span<const int32_t> x = summer_.Coordinates(list, 0),
                                   y = summer_.Coordinates(list, 1),
                                   z = summer_.Coordinates(list, 2);
    for (size_t i = 0; i < x.size(); ++i)
      points_.push_back({x[i] - c[0], y[i] - c[1], z[i] - c[2]});
  }
  std::array<double, 3> median{};
  for (size_t a = 0; a < 3 && (masks_[v] & FeatureBit(7)); ++a) {
    median_buffer_.resize(points_.size());
    for (size_t i = 0; i < points_.size(); ++i) median_buffer_[i] = points_[i][a];
    median[a] = detail::MedianOf(median_buffer_);
  }
  detail::PointFeatures(points_, detail::CentredMean(m, c), median, masks_[v], f);
}

void ModelFeatures::SumVoxels(uint32_t groups) {
  for (auto& m : moments_) m = detail::VoxelMoments{};
  const VoxelLookup& lookup = binner_.lookup();
  for (const uint32_t list : summer_.filled()) {
    const ListSums& sums = summer_.sums(list);
    for (const uint32_t v : lookup.Voxels(list))
      AddListSums(sums, groups_[v] & groups, moments_[v]);
  }
}

}  // namespace tessera
