#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/types.hpp>
#include <vector>

#include "core/types/point_cloud.h"

namespace tessera {

// What the Studio's 3D view draws (docs/studio.md, The 3D view), worked out without any graphics
// library so that it is tested like the rest of the core: the camera, the points' colours and the
// lines of the floor grid and of the parent volume B. The view only uploads and draws them.

// An orbit camera in the world frame (x forward, y left, z up): it looks at `target` from
// `distance_m` away, from the direction given by `yaw_deg` (about z, 0 = from +x, 180 = from the
// sensor's side) and `pitch_deg` (above the horizon).
struct OrbitCamera {
  Eigen::Vector3f target = {2.5f, 0.0f, 0.9f};
  float yaw_deg = 180.0f;
  float pitch_deg = 20.0f;
  float distance_m = 4.0f;
  float fov_deg = 50.0f;  // vertical

  Eigen::Vector3f Eye() const;
  Eigen::Matrix4f View() const;                    // world to eye, OpenGL conventions
  Eigen::Matrix4f Projection(float aspect) const;  // eye to clip, near 0.05 m, far 200 m

  // Mouse gestures: degrees per pixel for orbit; a pan moves the target with the pointer at the
  // target's depth; a zoom step brings the camera 10% closer (negative steps: farther).
  void Orbit(float dx_px, float dy_px);
  void Pan(float dx_px, float dy_px, int viewport_height_px);
  void Zoom(float steps);
};

// A camera that shows `world` (finite points) from behind the sensor, looking at the points' median
// position at the height of a person's chest, far enough back for most of them to be in view.
OrbitCamera FitCamera(const PointCloud& world);

// The finite points of a cloud, unorganized, with `kept[i]` the index in `cloud` of point i.
PointCloud FinitePoints(const PointCloud& cloud, std::vector<int32_t>* kept = nullptr);

enum class CloudColouring { kRgb, kHeight, kPerson };

// One colour per point (R, G, B): its own colour (grey without one), its height (the bird's-eye
// view's scale, floor blue to 2.5 m red), or its person's colour (person[i] indexes
// `person_colours`; -1 and clouds without persons are grey).
std::vector<uint8_t> PointColours(const PointCloud& cloud, CloudColouring colouring,
                                  const std::vector<int16_t>& person = {},
                                  const std::vector<cv::Scalar>& person_colours = {});

// Line segments as pairs of end points, a colour per end point.
struct LineSet {
  std::vector<float> xyz;    // 6 per segment
  std::vector<uint8_t> rgb;  // 6 per segment

  size_t segments() const { return xyz.size() / 6; }
  void Add(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const cv::Scalar& colour);
  void Append(const LineSet& other);
};

// The floor (z = 0) as a grid of `step_m` squares over [x0, x1] × [y0, y1], with the world's x and
// y axes drawn from the sensor in red and green.
LineSet FloorGrid(float x0, float x1, float y0, float y1, float step_m = 1.0f);
// The grid for `world`: over the points' extent (the bird's-eye view's fit) in whole metres.
LineSet FloorGridFor(const PointCloud& world);

// The 12 edges of the axis-aligned box [lo, hi] (a voxel of a tessellation).
LineSet BoxEdges(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const cv::Scalar& colour);

// The parent volume B of the first paper around a person, as the export's crop frame places it
// (docs/studio.md): depth_m along the line of sight from the sensor (turned by `bearing_rad` about
// z), width_m across, centred on the person's vertical axis at `axis`, from the floor to `top_m`
// (the person's head top: the classifier scales the person to B's height).
LineSet ParentVolumeEdges(const Eigen::Vector2f& axis, float bearing_rad, float top_m,
                          float depth_m, float width_m, const cv::Scalar& colour);

}  // namespace tessera
