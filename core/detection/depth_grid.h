#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "core/types/camera.h"

namespace tessera::detection {

// The organized world-frame cloud the detector works on (docs/design.md's world frame: x forward,
// y left, z up, the paper's frame), on a grid of step x step pixel blocks of the depth image:
// grid pixel (gu, gv) covers image pixels [gu step, (gu + 1) step) x [gv step, (gv + 1) step) and
// holds the nearest of their points. The paper's P (pixel to 3D point) is Point(); its Q (3D
// point to pixel) is Project(). Small holes enclosed by measured depth are filled (FillHoles).
struct DepthGrid {
  int width = 0;
  int height = 0;
  int step = 1;
  Intrinsics intrinsics;  // of the full-resolution depth image
  CameraToWorld camera_to_world = CameraToWorld::Identity();
  // Single precision (a micrometre at 10 m) halves the memory every stage streams through.
  std::vector<float> x, y, z;  // world; NaN where the depth is missing
  std::vector<float> range;    // camera z (depth) of the pixel; NaN where missing
  // 1 where the point is finite and between the floor margin and the maximum height (the points
  // the slices, the head model and the silhouette see).
  std::vector<uint8_t> usable;

  size_t Index(int gu, int gv) const {
    return static_cast<size_t>(gv) * static_cast<size_t>(width) + static_cast<size_t>(gu);
  }
  bool Inside(int gu, int gv) const { return gu >= 0 && gv >= 0 && gu < width && gv < height; }
  // Arithmetic on the points is in double, as everywhere else in the detector.
  double X(size_t i) const { return static_cast<double>(x[i]); }
  double Y(size_t i) const { return static_cast<double>(y[i]); }
  double Z(size_t i) const { return static_cast<double>(z[i]); }
  double Range(size_t i) const { return static_cast<double>(range[i]); }
  Eigen::Vector3d Point(size_t i) const { return {X(i), Y(i), Z(i)}; }
  // Grid coordinates (fractional) of a world point; nullopt behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& world) const;
  // Grid pixels per metre at camera depth `depth`, horizontally and vertically.
  double PixelsPerMetreU(double depth) const { return intrinsics.fx / (step * depth); }
  double PixelsPerMetreV(double depth) const { return intrinsics.fy / (step * depth); }
};

// The horizontal axis across the line of sight from the sensor to a world point (the person
// crop's y axis, docs/design.md): Lateral(x, y) is a point's coordinate along it. Widths of a
// person are measured along it, so they do not shrink with the person's bearing.
struct AcrossSight {
  explicit AcrossSight(const Eigen::Vector3d& p)
      : c(std::cos(std::atan2(p.y(), p.x()))), s(std::sin(std::atan2(p.y(), p.x()))) {}
  double Lateral(double x, double y) const { return -s * x + c * y; }
  double c, s;
};

// depth: CV_32FC1 camera z in metres (NaN, zero or negative = missing) of `intrinsics`' size.
// Throws std::invalid_argument for a depth image that does not match the intrinsics.
// Flying pixels are removed (RemoveFlyingPixels), then holes of up to `fill_radius` filled.
struct GridOptions {
  int step = 2;
  double floor_margin = 0.1;
  double max_height = 2.5;
  int fill_radius = 2;
  int min_neighbours = 2;  // RemoveFlyingPixels
};
DepthGrid MakeDepthGrid(const cv::Mat& depth, const Intrinsics& intrinsics,
                        const CameraToWorld& camera_to_world, const GridOptions& options);

// A depth sensor gives pixels on an object's outline a depth between the object's and the
// background's: such points float in the air above and beside heads, and would beat the real
// head top as the highest point of its column. A point is dropped when fewer than
// `min_neighbours` of its 8 neighbours lie within the depth sensor's noise of it
// (0.03 m + 0.01 m per square metre of depth, about four Kinect v1 depth steps). Works on
// `range`, before the points are computed.
void RemoveFlyingPixels(DepthGrid& grid, int min_neighbours);

// Structured light loses much of black hair and dark cloth (docs/detection.md): a grid pixel
// without depth gets the median depth of the measured pixels within `radius` when there are
// measured pixels on all four sides of it (left, right, above, below) within that radius, so holes
// are closed while outlines do not grow, and at least half of them lie within `spread` of the
// median (one surface, not a gap between two objects). Works on `range`, before the points are
// computed; returns the filled pixels.
std::vector<size_t> FillHoles(DepthGrid& grid, int radius, double spread);

}  // namespace tessera::detection
