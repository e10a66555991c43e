#pragma once

#include <opencv2/core/mat.hpp>

#include "core/types/camera.h"
#include "core/types/point_cloud.h"

namespace tessera {

// The pixels of one person (mask == instance, finite depth) as world-frame points with colour,
// unorganized. Depth CV_32FC1 metres, rgb CV_8UC3 R G B (may be empty), mask CV_16UC1.
PointCloud PersonPointsWorld(const cv::Mat& depth, const cv::Mat& rgb, const cv::Mat& mask,
                             uint16_t instance, const Intrinsics& intrinsics,
                             const CameraToWorld& camera_to_world);

// Median x/y of a world-frame cloud (the person's position, docs/design.md, Distance); NaN when
// empty.
Eigen::Vector2d MedianXY(const PointCloud& world);

// The person crop convention (docs/design.md, Person crop; the SRL dataset's): world axes turned
// about z so that +x points along the line of sight from the sensor to the person, median x/y at
// the origin, z unchanged (feet at z = 0 because the world floor is at z = 0).
PointCloud ToCropFrame(const PointCloud& world);

// The points of a crop-frame cloud within `radius` metres of the z axis: what a tracker's
// segmentation keeps of a person (flying pixels of the silhouette reach far behind it).
PointCloud WithinRadius(const PointCloud& crop, double radius);

}  // namespace tessera
