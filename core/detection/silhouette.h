#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "core/detection/depth_grid.h"
#include "core/detection/detector_options.h"
#include "core/types/ground_truth.h"

namespace tessera::detection {

// The silhouette M of Sec. 4: grid pixels grown from the head top over the 4-neighbourhood,
// each within c1 of the region pixel it was reached from (Eq. 6) and within c2 of the head top
// (Eq. 7), and inside the box SilhouetteOptions draws around the head top (an arm's reach in
// front, a back's depth behind, an arm's span to either side; docs/detection.md). The floor is
// not usable, so it never joins.
struct Silhouette {
  std::vector<uint32_t> pixels;  // grid indices, in the order they were reached
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // Eq. 9: mean of the points
  PixelBox box;  // full-resolution pixels covered by the grid pixels, half-open

  bool Empty() const { return pixels.empty(); }
};

// Where a silhouette starts, in grid pixels. The head top is the reference of the distance
// bounds, and the growth also starts at the head's middle point below it (Eq. 1): a head top at
// 3-5 m is often a mixed pixel of the head's outline, between the head and the wall and a few
// depth steps from both, from which no neighbour is within c1 (docs/detection.md).
struct SilhouetteSeed {
  int u = 0, v = 0;   // the head top
  int middle_v = -1;  // the middle point's row on the same column; -1: none
};

// The silhouettes of the persons of one frame grown together, breadth first from all heads at
// once: a pixel two persons could both reach (hands touching, one person behind another) goes
// to the one that reaches it in fewer steps, instead of both silhouettes taking both persons.
// The result is in the seeds' order.
// With `slice_labels` (DepthSlices::label), a region grows only over the binary image of its
// seed's slice and the slices in front of it (as the paper grows M on I, with an arm pointing at
// the sensor allowed to reach nearer): a wall or sofa just behind a person, which the distance
// tests let through, is another slice.
std::vector<Silhouette> GrowSilhouettes(const DepthGrid& grid,
                                        const std::vector<SilhouetteSeed>& seeds,
                                        const SilhouetteOptions& options,
                                        const std::vector<uint8_t>* slice_labels = nullptr);

// The silhouette on the full-resolution depth image: a pixel is the person's when the grid
// pixel it falls into is and its depth lies within c1 of that grid pixel's (the same surface:
// the block's pixels are on almost the same ray). CV_8UC1 of the silhouette's box (all of the
// person's pixels lie in it; a frame-sized mask would cost a frame's memset per person),
// 255 = person. depth: CV_32FC1 metres, as the grid's.
cv::Mat FullResolutionMask(const DepthGrid& grid, const Silhouette& silhouette,
                           const cv::Mat& depth, const SilhouetteOptions& options);

}  // namespace tessera::detection
