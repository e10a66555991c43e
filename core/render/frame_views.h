#pragma once

#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/types/ground_truth.h"
#include "core/types/point_cloud.h"

namespace tessera {

// Images for looking at a frame (`tessera render-frame`, reports). All returned images are CV_8UC3
// in R, G, B order.

// A labelled box to draw: the detection's pixel box and its person code, in `colour` (R, G, B;
// yellow when unset), with its hands' pixels drawn as rings.
struct ViewAnnotation {
  std::string label;
  std::optional<PixelBox> box;
  std::optional<Eigen::Vector3d> centroid_world;
  std::optional<cv::Scalar> colour;
  std::vector<cv::Point> hands;
};

// A colour of a small palette for `key` (a track's name), the same for the same key in every
// frame, so a track keeps its colour as the frames go by.
cv::Scalar TrackColour(const std::string& key);

// A point's colour by its height above the floor: blue at z = 0 to red at `max_height_m` (R, G, B).
cv::Vec3b HeightColour(float z, double max_height_m = 2.5);

// The RGB image with the annotations' boxes drawn.
cv::Mat RgbView(const cv::Mat& rgb, const std::vector<ViewAnnotation>& annotations);

// Depth (CV_32FC1 metres) as a colour map over [near, far]; missing pixels black.
cv::Mat DepthView(const cv::Mat& depth, const std::vector<ViewAnnotation>& annotations,
                  double near_m = 0.4, double far_m = 8.0);

struct BirdsEyeOptions {
  double forward_m = 8.0;  // world x shown: [0, forward_m]
  double side_m = 4.0;     // world y shown: [-side_m, side_m]
  double pixels_per_m = 80.0;
  double max_height_m = 2.5;   // points above are left out (ceiling)
  double floor_band_m = 0.03;  // points below are the floor, drawn dim
};

// The view range that holds nearly all of the cloud (the 98th percentile of x and |y|, so a few
// far flying pixels do not shrink everything), in whole metres, at about 640 pixels across.
BirdsEyeOptions FitBirdsEye(const PointCloud& world_cloud);

// A world-frame cloud seen from above: x forward points up the image, y left points left; the
// sensor sits at the bottom centre. Points coloured by their RGB (or height), a 1 m grid, and the
// annotations' centroids as labelled circles.
cv::Mat BirdsEyeView(const PointCloud& world_cloud, const std::vector<ViewAnnotation>& annotations,
                     const BirdsEyeOptions& options = {});

}  // namespace tessera
