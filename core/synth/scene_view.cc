// Where in a room a person can be and still be seen: the horizontal field of view of the sensor
// as bearing limits, and the free floor between walls and props. Used by the motion planners.

#include <algorithm>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth::internal {

FloorView::FloorView(const View& view, const Room& room) : room_(room) {
  Intrinsics k = view.intrinsics;
  if (!k.IsValid()) k = {512, 424, 365.0, 365.0, 255.5, 211.5};  // Kinect v2
  const Eigen::Matrix3d r = view.camera_to_world.topLeftCorner<3, 3>();
  left_ = kPi;
  right_ = -kPi;
  // The image's left and right edges at its top, middle and bottom rows: the narrowest pair
  // bounds the bearings a standing person is seen at whatever the sensor's tilt.
  for (const double v : {0.0, k.cy, k.height - 1.0}) {
    for (const double u : {-0.5, k.width - 0.5}) {
      const Eigen::Vector3d d = r * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double b = std::atan2(d.y(), d.x());
      if (u < 0.0) {
        left_ = std::min(left_, b);
      } else {
        right_ = std::max(right_, b);
      }
    }
  }
}

bool FloorView::InView(const Eigen::Vector2d& p, double lateral_margin) const {
  const double d = p.norm();
  if (d < 1e-6) return false;
  const double b = std::atan2(p.y(), p.x());
  const double m = std::atan2(lateral_margin, d);
  return b >= right_ + m && b <= left_ - m;
}

bool FloorView::Free(const Eigen::Vector2d& p, double clearance) const {
  if (p.x() > room_.back_wall_x - clearance - 0.1 || std::abs(p.y()) > room_.half_width - clearance)
    return false;
  for (const Prop& prop : room_.props) {
    if (FootprintDistance(prop, p) < clearance) return false;
  }
  return true;
}

bool FloorView::Usable(const Eigen::Vector2d& p, double dmin, double dmax, double margin) const {
  const double d = p.norm();
  return d >= dmin && d <= dmax && InView(p, margin) && Free(p, 0.35);
}

bool FloorView::SegmentUsable(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double dmin,
                              double dmax, double margin) const {
  const int n = 2 + static_cast<int>((b - a).norm() / 0.1);
  for (int i = 0; i <= n; ++i) {
    if (!Usable(a + (b - a) * (static_cast<double>(i) / n), dmin, dmax, margin)) return false;
  }
  return true;
}

Eigen::Vector2d FloorView::Draw(Rng& rng, double dmin, double dmax, double margin,
                                const Eigen::Vector2d& fallback) const {
  for (int i = 0; i < 200; ++i) {
    const double d = rng.Uniform(dmin, dmax);
    const double b = rng.Uniform(right_, left_);
    const Eigen::Vector2d p = d * Eigen::Vector2d(std::cos(b), std::sin(b));
    if (Usable(p, dmin, dmax, margin)) return p;
  }
  return fallback;
}

}  // namespace tessera::synth::internal
