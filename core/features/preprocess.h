#pragma once

#include <cstdint>
#include <vector>

#include "core/tessellation/tessellation.h"
#include "core/types/point_cloud.h"

namespace tessera {

// The pre-processing of Sec. III-D of the first paper, on a cloud in the crop frame
// (docs/design.md, Person crop: feet at z = 0, the person's axis at x = y = 0).

// Stretches z uniformly so that the highest finite point is at `height` (the paper: 1.8 m), x and y
// unaltered, so persons of every stature fill B alike. A cloud with no point above the floor is
// returned as it is. NaN points stay NaN.
PointCloud ScaleToHeight(const PointCloud& crop, double height = 1.8);

// The finite points inside the closed parent volume B = [-D/2, D/2] x [-W/2, W/2] x [0, H] of
// `options` (W along y, D along x, as in docs/tessellations.md); the rest cannot fall in a voxel.
// A point is inside when its coordinates, as doubles, are: the voxels' faces are compared in
// double (VoxelBounds::Contains), so 0.3f (0.30000001) is outside a B whose face is at 0.3 and
// every point kept lies in exactly one voxel of each tessellation.
PointCloud CropToBox(const PointCloud& crop, const TessellationOptions& options);

// The largest float whose value is at most `bound`: `x <= FloatAtMost(b)` in float is exactly
// `double(x) <= b`, which lets float code (the classifier's) crop as CropToBox does.
float FloatAtMost(double bound);

// The voxel filter: a voxel is kept unless it held fewer than 4 points in at least `fraction` (the
// paper: 30%) of the training samples. sparse[v] = training samples in which voxel v held fewer
// than 4 points. Decided on the training split only, never on the test split.
std::vector<bool> InformativeVoxels(const std::vector<int64_t>& sparse, int64_t training_samples,
                                    double fraction = 0.3);

}  // namespace tessera
