#pragma once

// Private to raycast.cc and its tests: the primitives in the camera frame and their exact ray
// intersections. Rays leave the camera centre along d = ((u - cx) / fx, (v - cy) / fy, 1), so the
// ray parameter t is the camera z of the hit.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/synth/primitives.h"
#include "core/synth/raycast.h"

namespace tessera::synth::detail {

// Hits nearer than this are dropped: the sensor sees nothing there (its range starts at ~0.5 m),
// and projecting points this close to the camera centre would only cost precision.
inline constexpr double kNearZ = 0.05;
inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

struct CamPrim {
  Shape shape = Shape::kEllipsoid;
  // Ellipsoid: `m` maps camera points to the unit sphere, m (p - centre); `origin` = m (-centre).
  // Box: `m` = rotation^T (camera to box axes), `origin` = box coordinates of the camera centre.
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // ellipsoid, box; sphere of a degenerate cone
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half extents
  // Round cone and cone: axis from p0 (radius r0) to p1 (radius r1), unit `axis`, `length`.
  Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double length = 0.0;
  double r0 = 0.0;
  double r1 = 0.0;
  double sin_a = 0.0;   // round cone: sine of the tangent cone's half angle, (r0 - r1) / length
  double cos2_a = 1.0;  // its cosine squared
  double slope = 0.0;   // cone: radius change per metre along the axis
  bool sphere = false;  // round cone where one sphere holds the other: just the bigger sphere
  double sphere_r = 0.0;
  bool has_clip = false;
  Eigen::Vector3d clip_n = Eigen::Vector3d::Zero();  // camera frame: keep clip_n.p + clip_w >= 0
  double clip_w = 0.0;
  // Camera-frame axis-aligned bounds (of the unclipped primitive).
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

// `rotation` and `translation` map world points to the camera frame.
CamPrim ToCamera(const Primitive& primitive, const Eigen::Matrix3d& rotation,
                 const Eigen::Vector3d& translation);

// Entry and exit of the ray t d through each (convex, unclipped) shape; false when it misses.
// Inline: they are the inner loops of the renderer.

// Both roots of a t^2 + 2 b t + c = 0, smaller first when a > 0.
inline bool SolveQuadratic(double a, double b, double c, double& t0, double& t1) {
  const double disc = b * b - a * c;
  if (disc < 0.0) return false;
  if (std::abs(a) < 1e-14) {
    if (std::abs(b) < 1e-14) return false;
    t0 = t1 = -c / (2.0 * b);
    return true;
  }
  const double root = std::sqrt(disc);
  t0 = (-b - root) / a;
  t1 = (-b + root) / a;
  return true;
}

inline bool IntersectEllipsoid(const CamPrim& p, const Eigen::Vector3d& d, double& t_in,
                               double& t_out) {
  const Eigen::Vector3d dl = p.m * d;
  return SolveQuadratic(dl.squaredNorm(), p.origin.dot(dl), p.origin.squaredNorm() - 1.0, t_in,
                        t_out);
}

inline bool IntersectSphere(const Eigen::Vector3d& centre, double radius, const Eigen::Vector3d& d,
                            double& t_in, double& t_out) {
  return SolveQuadratic(d.squaredNorm(), -centre.dot(d), centre.squaredNorm() - radius * radius,
                        t_in, t_out);
}

// Keeps the smallest and largest of the candidate hits seen so far.
struct HitSpan {
  double t_in = kNoHit;
  double t_out = -kNoHit;
  void Add(double t) {
    t_in = std::min(t_in, t);
    t_out = std::max(t_out, t);
  }
  bool Valid() const { return t_in <= t_out; }
};

// The convex hull of two spheres is the union of both spheres and the frustum between the circles
// where the tangent cone touches them, so along a ray it spans from the first to the last of the
// sphere hits and the tangent-cone hits that fall inside that frustum. Tangent cone, in axial
// coordinate s and radial distance rho from p0: rho cos(a) + s sin(a) = r0, touching sphere 0 at
// s = r0 sin(a) and sphere 1 at s = length + r1 sin(a).
inline bool IntersectRoundCone(const CamPrim& p, const Eigen::Vector3d& d, double& t_in,
                               double& t_out) {
  if (p.sphere) return IntersectSphere(p.centre, p.sphere_r, d, t_in, t_out);
  HitSpan span;
  double a0 = 0.0;
  double a1 = 0.0;
  if (IntersectSphere(p.p0, p.r0, d, a0, a1)) {
    span.Add(a0);
    span.Add(a1);
  }
  const Eigen::Vector3d p1 = p.p0 + p.length * p.axis;
  if (IntersectSphere(p1, p.r1, d, a0, a1)) {
    span.Add(a0);
    span.Add(a1);
  }
  const Eigen::Vector3d w = -p.p0;
  const double s0 = w.dot(p.axis);
  const double sd = d.dot(p.axis);
  const double qa = p.cos2_a * d.squaredNorm() - sd * sd;
  const double qb = p.cos2_a * w.dot(d) - s0 * sd + p.r0 * p.sin_a * sd;
  const double r = p.r0 - p.sin_a * s0;
  const double qc = p.cos2_a * (w.squaredNorm() - s0 * s0) - r * r;
  if (SolveQuadratic(qa, qb, qc, a0, a1)) {
    const double s_lo = p.r0 * p.sin_a;
    const double s_hi = p.length + p.r1 * p.sin_a;
    for (const double t : {a0, a1}) {
      const double s = s0 + t * sd;
      if (s >= s_lo && s <= s_hi) span.Add(t);
    }
  }
  t_in = span.t_in;
  t_out = span.t_out;
  return span.Valid();
}

// Truncated cone with flat caps: lateral surface rho = r0 + slope s for s in [0, length], discs
// of radius r0 at s = 0 and r1 at s = length.
inline bool IntersectCone(const CamPrim& p, const Eigen::Vector3d& d, double& t_in, double& t_out) {
  HitSpan span;
  const Eigen::Vector3d w = -p.p0;
  const double s0 = w.dot(p.axis);
  const double sd = d.dot(p.axis);
  const double k = p.slope;
  const double r = p.r0 + k * s0;
  const double qa = d.squaredNorm() - (1.0 + k * k) * sd * sd;
  const double qb = w.dot(d) - s0 * sd - k * sd * r;
  const double qc = w.squaredNorm() - s0 * s0 - r * r;
  double a0 = 0.0;
  double a1 = 0.0;
  if (SolveQuadratic(qa, qb, qc, a0, a1)) {
    for (const double t : {a0, a1}) {
      const double s = s0 + t * sd;
      if (s >= 0.0 && s <= p.length) span.Add(t);
    }
  }
  if (std::abs(sd) > 1e-14) {
    const double tc0 = -s0 / sd;
    if ((w + tc0 * d).squaredNorm() <= p.r0 * p.r0) span.Add(tc0);
    const double tc1 = (p.length - s0) / sd;
    if ((w + tc1 * d - p.length * p.axis).squaredNorm() <= p.r1 * p.r1) span.Add(tc1);
  }
  t_in = span.t_in;
  t_out = span.t_out;
  return span.Valid();
}

// Slabs in the box's own axes.
inline bool IntersectBox(const CamPrim& p, const Eigen::Vector3d& d, double& t_in, double& t_out) {
  const Eigen::Vector3d dl = p.m * d;
  double lo = -kNoHit;
  double hi = kNoHit;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dl[i]) < 1e-300) {
      if (std::abs(p.origin[i]) > p.half[i]) return false;
      continue;
    }
    const double inv = 1.0 / dl[i];
    double ta = (-p.half[i] - p.origin[i]) * inv;
    double tb = (p.half[i] - p.origin[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
  }
  t_in = lo;
  t_out = hi;
  return lo <= hi;
}

template <Shape S>
inline bool IntersectAs(const CamPrim& p, const Eigen::Vector3d& d, double& t_in, double& t_out) {
  if constexpr (S == Shape::kEllipsoid) return IntersectEllipsoid(p, d, t_in, t_out);
  if constexpr (S == Shape::kRoundCone) return IntersectRoundCone(p, d, t_in, t_out);
  if constexpr (S == Shape::kCone) return IntersectCone(p, d, t_in, t_out);
  if constexpr (S == Shape::kBox) return IntersectBox(p, d, t_in, t_out);
}

// The visible hit: the entry if the clip plane keeps it, else the exit if that is kept; kNoHit
// when the ray misses, everything is clipped or the entry is nearer than kNearZ.
template <Shape S>
inline double VisibleHitAs(const CamPrim& p, const Eigen::Vector3d& d) {
  double t_in = 0.0;
  double t_out = 0.0;
  if (!IntersectAs<S>(p, d, t_in, t_out) || t_in < kNearZ) return kNoHit;
  if (!p.has_clip) return t_in;
  const double nd = p.clip_n.dot(d);
  if (nd * t_in + p.clip_w >= 0.0) return t_in;
  if (nd * t_out + p.clip_w >= 0.0) return t_out;
  return kNoHit;
}

inline double VisibleHit(const CamPrim& p, const Eigen::Vector3d& d) {
  switch (p.shape) {
    case Shape::kEllipsoid:
      return VisibleHitAs<Shape::kEllipsoid>(p, d);
    case Shape::kRoundCone:
      return VisibleHitAs<Shape::kRoundCone>(p, d);
    case Shape::kCone:
      return VisibleHitAs<Shape::kCone>(p, d);
    case Shape::kBox:
      return VisibleHitAs<Shape::kBox>(p, d);
  }
  return kNoHit;
}

// Unit outward surface normal at a point on the primitive's surface (camera frame).
Eigen::Vector3d NormalAt(const CamPrim& p, const Eigen::Vector3d& point);

// Per pixel: nearest depth and a code, (primitive index << 3) | face, where face 0-5 is the
// rasterised box face (axis face / 2, positive side when odd) and kFaceFromPoint asks for the
// normal to be computed from the hit point.
inline constexpr int32_t kFaceFromPoint = 7;
inline constexpr int32_t kNoCode = -1;

struct DepthBuffer {
  int width = 0;
  int height = 0;
  std::vector<float> z;
  std::vector<int32_t> code;
  DepthBuffer() = default;
  DepthBuffer(int w, int h) { Reset(w, h); }
  // Keeps the allocation: fresh pages cost more than filling them (one fault per 4 KiB).
  void Reset(int w, int h) {
    width = w;
    height = h;
    z.assign(Size(w, h), std::numeric_limits<float>::infinity());
    code.assign(Size(w, h), kNoCode);
  }
  static size_t Size(int w, int h) { return static_cast<size_t>(w) * static_cast<size_t>(h); }
  float* ZRow(int v) { return z.data() + Size(width, v); }
  int32_t* CodeRow(int v) { return code.data() + Size(width, v); }
};

struct CameraFrame {
  Eigen::Matrix3d rotation;  // world to camera
  Eigen::Vector3d translation;
};
CameraFrame WorldToCamera(const CameraToWorld& camera_to_world);

std::vector<CamPrim> ToCamera(const PrimitiveList& primitives, const CameraFrame& frame);

// Depth (NaN for no hit), normals facing the camera, primitive and instance images.
IdealImage MakeIdealImage(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                          const PrimitiveList& primitives, const std::vector<CamPrim>& cam,
                          const DepthBuffer& buffer);

// Every pixel against every primitive, no culling and no box rasterisation: the reference the
// culled renderer is tested against.
IdealImage RenderIdealBruteForce(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                                 const PrimitiveList& primitives);

}  // namespace tessera::synth::detail
