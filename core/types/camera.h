#pragma once

#include <Eigen/Core>

namespace tessera {

// Pinhole intrinsics of the depth image (RGB is registered to it). Pixel (u, v) is the centre of
// column u, row v, so x = (u - cx) * z / fx (docs/design.md, Conventions).
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  bool IsValid() const { return width > 0 && height > 0 && fx > 0.0 && fy > 0.0; }
};

// Kinect v1 defaults (fx = fy = 525 at 640x480, principal point at the image centre), scaled to
// the image's width, for recordings that carry no calibration.
inline Intrinsics KinectV1Intrinsics(int width, int height) {
  const double f = 525.0 * width / 640.0;
  return {width, height, f, f, (width - 1) / 2.0, (height - 1) / 2.0};
}

// Camera-to-world transform. World: x forward, y left, z up, floor at z = 0, sensor at x = y = 0.
using CameraToWorld = Eigen::Matrix4d;

}  // namespace tessera
