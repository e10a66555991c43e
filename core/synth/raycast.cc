#include "core/synth/raycast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/synth/raycast_shapes.h"

namespace tessera::synth {
namespace {

using detail::CamPrim;
using detail::DepthBuffer;
using detail::kNearZ;

// Ray directions of the pixel centres: d = (xs[u], ys[v], 1).
struct PixelRays {
  std::vector<double> xs;
  std::vector<double> ys;
  explicit PixelRays(const Intrinsics& k)
      : xs(static_cast<size_t>(k.width)), ys(static_cast<size_t>(k.height)) {
    for (int u = 0; u < k.width; ++u) xs[static_cast<size_t>(u)] = (u - k.cx) / k.fx;
    for (int v = 0; v < k.height; ++v) ys[static_cast<size_t>(v)] = (v - k.cy) / k.fy;
  }
};

// Inclusive pixel rectangle.
struct Rect {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  bool Empty() const { return u1 < u0 || v1 < v0; }
};

// Pixels whose centres can see the primitive's camera-frame bounds. Bounds reaching behind the
// near plane project without limit, so such primitives get the whole screen.
Rect ScreenRect(const CamPrim& c, const Intrinsics& k) {
  if (c.hi.z() < kNearZ) return {};
  if (c.lo.z() < kNearZ) return {0, 0, k.width - 1, k.height - 1};
  double x_lo = detail::kNoHit, x_hi = -detail::kNoHit, y_lo = detail::kNoHit,
         y_hi = -detail::kNoHit;
  for (const double z : {c.lo.z(), c.hi.z()}) {
    for (const double x : {c.lo.x(), c.hi.x()}) {
      x_lo = std::min(x_lo, x / z);
      x_hi = std::max(x_hi, x / z);
    }
    for (const double y : {c.lo.y(), c.hi.y()}) {
      y_lo = std::min(y_lo, y / z);
      y_hi = std::max(y_hi, y / z);
    }
  }
  const auto lo = [](double p, int size) {
    return static_cast<int>(std::clamp(std::ceil(p), 0.0, static_cast<double>(size)));
  };
  const auto hi = [](double p, int size) {
    return static_cast<int>(std::clamp(std::floor(p), -1.0, static_cast<double>(size - 1)));
  };
  return {lo(x_lo * k.fx + k.cx, k.width), lo(y_lo * k.fy + k.cy, k.height),
          hi(x_hi * k.fx + k.cx, k.width), hi(y_hi * k.fy + k.cy, k.height)};
}

template <Shape S>
void CastRect(const CamPrim& c, int32_t code, const Rect& r, const PixelRays& rays,
              DepthBuffer& buffer) {
  // A pixel already nearer than the primitive's nearest point cannot change.
  const float z_min = static_cast<float>(c.lo.z());
  for (int v = r.v0; v <= r.v1; ++v) {
    float* z = buffer.ZRow(v);
    int32_t* id = buffer.CodeRow(v);
    const double y = rays.ys[static_cast<size_t>(v)];
    for (int u = r.u0; u <= r.u1; ++u) {
      if (z[u] <= z_min) continue;
      const double t =
          detail::VisibleHitAs<S>(c, Eigen::Vector3d(rays.xs[static_cast<size_t>(u)], y, 1.0));
      if (t < static_cast<double>(z[u])) {
        z[u] = static_cast<float>(t);
        id[u] = code;
      }
    }
  }
}

void Cast(const CamPrim& c, int32_t code, const Rect& r, const PixelRays& rays,
          DepthBuffer& buffer) {
  switch (c.shape) {
    case Shape::kEllipsoid:
      return CastRect<Shape::kEllipsoid>(c, code, r, rays, buffer);
    case Shape::kRoundCone:
      return CastRect<Shape::kRoundCone>(c, code, r, rays, buffer);
    case Shape::kCone:
      return CastRect<Shape::kCone>(c, code, r, rays, buffer);
    case Shape::kBox:
      return CastRect<Shape::kBox>(c, code, r, rays, buffer);
  }
}

// Up to 5 vertices: a quad clipped by one plane.
struct Polygon {
  std::array<Eigen::Vector3d, 8> p;
  int n = 0;
  void Add(const Eigen::Vector3d& q) { p[static_cast<size_t>(n++)] = q; }
};

// Sutherland-Hodgman against z >= kNearZ.
Polygon ClipNear(const Polygon& in) {
  Polygon out;
  for (int i = 0; i < in.n; ++i) {
    const Eigen::Vector3d& a = in.p[static_cast<size_t>(i)];
    const Eigen::Vector3d& b = in.p[static_cast<size_t>((i + 1) % in.n)];
    const bool a_in = a.z() >= kNearZ;
    const bool b_in = b.z() >= kNearZ;
    if (a_in) out.Add(a);
    if (a_in != b_in) out.Add(a + (b - a) * ((kNearZ - a.z()) / (b.z() - a.z())));
  }
  return out;
}

// Inverse depth of a plane is affine in the pixel coordinates: 1/z = a u + b v + c.
struct InverseDepthPlane {
  float a, b, c;
};

// Fills the pixel centres inside the convex, projected polygon `px` (pixel coordinates).
void FillPolygon(const std::array<Eigen::Vector2d, 8>& px, int n, const InverseDepthPlane& plane,
                 int32_t code, DepthBuffer& buffer) {
  double y_lo = detail::kNoHit, y_hi = -detail::kNoHit;
  for (int i = 0; i < n; ++i) {
    y_lo = std::min(y_lo, px[static_cast<size_t>(i)].y());
    y_hi = std::max(y_hi, px[static_cast<size_t>(i)].y());
  }
  const int v0 = static_cast<int>(std::max(0.0, std::ceil(y_lo)));
  const int v1 = static_cast<int>(std::min(buffer.height - 1.0, std::floor(y_hi)));
  for (int v = v0; v <= v1; ++v) {
    double x_lo = detail::kNoHit, x_hi = -detail::kNoHit;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d& a = px[static_cast<size_t>(i)];
      const Eigen::Vector2d& b = px[static_cast<size_t>((i + 1) % n)];
      if (v < std::min(a.y(), b.y()) || v > std::max(a.y(), b.y())) continue;
      const double x =
          a.y() == b.y() ? a.x() : a.x() + (v - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      const double x2 = a.y() == b.y() ? b.x() : x;
      x_lo = std::min({x_lo, x, x2});
      x_hi = std::max({x_hi, x, x2});
    }
    const int u0 = static_cast<int>(std::max(0.0, std::ceil(x_lo)));
    const int u1 = static_cast<int>(std::min(buffer.width - 1.0, std::floor(x_hi)));
    float* z = buffer.ZRow(v);
    int32_t* id = buffer.CodeRow(v);
    const float row = plane.b * static_cast<float>(v) + plane.c;
    for (int u = u0; u <= u1; ++u) {
      const float depth = 1.0f / (plane.a * static_cast<float>(u) + row);
      if (depth < z[u]) {
        z[u] = depth;
        id[u] = code;
      }
    }
  }
}

// Boxes are flat-faced, so their front faces are scan converted instead of ray cast: one
// division per covered pixel, and the room's walls and floor cover the whole image.
void RasteriseBox(const CamPrim& c, int32_t index, const Intrinsics& k, DepthBuffer& buffer) {
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const Eigen::Vector3d n = ((face & 1) != 0 ? 1.0 : -1.0) * c.m.row(axis).transpose();
    const Eigen::Vector3d centre = c.centre + c.half[axis] * n;
    const double plane_d = n.dot(centre);
    if (plane_d >= 0.0) continue;  // faces away from the camera (or edge on)
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    const Eigen::Vector3d e1 = c.half[a1] * c.m.row(a1).transpose();
    const Eigen::Vector3d e2 = c.half[a2] * c.m.row(a2).transpose();
    Polygon quad;
    quad.Add(centre + e1 + e2);
    quad.Add(centre - e1 + e2);
    quad.Add(centre - e1 - e2);
    quad.Add(centre + e1 - e2);
    const Polygon clipped = ClipNear(quad);
    if (clipped.n < 3) continue;
    std::array<Eigen::Vector2d, 8> px;
    for (int i = 0; i < clipped.n; ++i) {
      const Eigen::Vector3d& q = clipped.p[static_cast<size_t>(i)];
      px[static_cast<size_t>(i)] = {k.fx * q.x() / q.z() + k.cx, k.fy * q.y() / q.z() + k.cy};
    }
    // n.(z d) = plane_d with d = ((u - cx) / fx, (v - cy) / fy, 1).
    const InverseDepthPlane plane{
        static_cast<float>(n.x() / (k.fx * plane_d)), static_cast<float>(n.y() / (k.fy * plane_d)),
        static_cast<float>((n.z() - n.x() * k.cx / k.fx - n.y() * k.cy / k.fy) / plane_d)};
    FillPolygon(px, clipped.n, plane, (index << 3) | face, buffer);
  }
}

void Render(const Intrinsics& k, const std::vector<CamPrim>& cam, DepthBuffer& buffer) {
  const PixelRays rays(k);
  // Curved primitives nearest first, so that hidden ones mostly stop at the z_min test.
  std::vector<int32_t> order(cam.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    return cam[static_cast<size_t>(a)].lo.z() < cam[static_cast<size_t>(b)].lo.z();
  });
  for (const int32_t i : order) {
    const CamPrim& c = cam[static_cast<size_t>(i)];
    if (c.shape == Shape::kBox && !c.has_clip) {
      if (c.hi.z() >= kNearZ) RasteriseBox(c, i, k, buffer);
      continue;
    }
    const Rect r = ScreenRect(c, k);
    if (!r.Empty()) Cast(c, (i << 3) | detail::kFaceFromPoint, r, rays, buffer);
  }
}

}  // namespace

IdealImage RenderIdeal(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                       const PrimitiveList& primitives) {
  const std::vector<CamPrim> cam =
      detail::ToCamera(primitives, detail::WorldToCamera(camera_to_world));
  thread_local DepthBuffer buffer;
  buffer.Reset(intrinsics.width, intrinsics.height);
  Render(intrinsics, cam, buffer);
  return detail::MakeIdealImage(intrinsics, camera_to_world, primitives, cam, buffer);
}

int64_t UnoccludedPixelCount(const Intrinsics& intrinsics, const CameraToWorld& camera_to_world,
                             const PrimitiveList& primitives, uint16_t instance, double margin) {
  return UnoccludedCoverageOf(intrinsics, camera_to_world, primitives, instance, margin).pixels;
}

bool IsHeadPart(Part part) {
  return part == Part::kHead || part == Part::kHair || part == Part::kAccessory;
}

UnoccludedCoverage UnoccludedCoverageOf(const Intrinsics& intrinsics,
                                        const CameraToWorld& camera_to_world,
                                        const PrimitiveList& primitives, uint16_t instance,
                                        double margin) {
  PrimitiveList own;
  for (const Primitive& p : primitives) {
    if (p.instance == instance) own.push_back(p);
  }
  if (own.empty()) return {};
  const int extra_u = static_cast<int>(std::lround(std::max(0.0, margin) * intrinsics.width));
  const int extra_v = static_cast<int>(std::lround(std::max(0.0, margin) * intrinsics.height));
  Intrinsics wide = intrinsics;
  wide.width += 2 * extra_u;
  wide.height += 2 * extra_v;
  wide.cx += extra_u;
  wide.cy += extra_v;
  thread_local DepthBuffer buffer;
  buffer.Reset(wide.width, wide.height);
  Render(wide, detail::ToCamera(own, detail::WorldToCamera(camera_to_world)), buffer);
  UnoccludedCoverage coverage;
  for (const int32_t code : buffer.code) {
    if (code == detail::kNoCode) continue;
    ++coverage.pixels;
    if (IsHeadPart(own[static_cast<size_t>(code >> 3)].part)) ++coverage.head_pixels;
  }
  return coverage;
}

}  // namespace tessera::synth
