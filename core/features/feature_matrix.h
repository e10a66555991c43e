#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/features/preprocess.h"
#include "core/features/voxel_features.h"
#include "core/tessellation/tessellation.h"
#include "core/types/point_cloud.h"

namespace tessera {

// The full feature vector of a sample (Sec. III-B: the features of all voxels of all
// tessellations stacked): column = voxel * kFeatureCount + feature, voxels in
// TessellationSet::voxels order, features in table order (f1 is 0). float32, NaN = missing.
inline size_t FeatureColumn(size_t voxel, int feature) {
  return voxel * size_t{kFeatureCount} + static_cast<size_t>(feature);
}
inline size_t FeatureColumnCount(const TessellationSet& set) {
  return set.voxels.size() * size_t{kFeatureCount};
}

// What runs before the features (Sec. III-D): the z scaling (switchable), then the crop to B.
struct PreprocessOptions {
  bool scale = true;
  double scale_height = 1.8;  // the paper's h
};
PointCloud Preprocess(const PointCloud& crop, const PreprocessOptions& options,
                      const TessellationOptions& box);

// Fills `row` (FeatureColumnCount(set) floats) with every feature of every voxel of `set`, on a
// cloud already preprocessed (inside B). Each voxel's values equal ComputeFeaturesOfPoints on
// the points Voxel::Contains accepts, with N = the cloud's finite points, rounded to float.
// One pass per tessellation bins the points (no per-voxel scan of the cloud).
void ComputeFeatureRow(const PointCloud& cloud_in_box, const TessellationSet& set,
                       std::span<float> row);

}  // namespace tessera
