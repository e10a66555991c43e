#include <algorithm>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth::internal {

Eigen::Matrix3d RotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d RotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }
Eigen::Matrix3d RotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix(); }

Eigen::Matrix3d FrameAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint) {
  const Eigen::Vector3d z = axis.normalized();
  Eigen::Vector3d x = hint - hint.dot(z) * z;
  if (x.norm() < 1e-6) x = z.unitOrthogonal();
  x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

Primitive MakeEllipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii,
                        const Eigen::Matrix3d& rotation, const Material& material, Part part) {
  Primitive p;
  p.shape = Shape::kEllipsoid;
  p.centre = centre;
  p.radii = radii;
  p.rotation = rotation;
  p.material = material;
  p.part = part;
  return p;
}

Primitive MakeRoundCone(const Eigen::Vector3d& p0, double r0, const Eigen::Vector3d& p1, double r1,
                        const Material& material, Part part) {
  Primitive p;
  p.shape = Shape::kRoundCone;
  p.p0 = p0;
  p.p1 = p1;
  p.r0 = r0;
  p.r1 = r1;
  p.centre = 0.5 * (p0 + p1);
  p.material = material;
  p.part = part;
  return p;
}

Primitive MakeCone(const Eigen::Vector3d& p0, double r0, const Eigen::Vector3d& p1, double r1,
                   const Material& material, Part part) {
  Primitive p = MakeRoundCone(p0, r0, p1, r1, material, part);
  p.shape = Shape::kCone;
  return p;
}

Primitive MakeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents,
                  const Eigen::Matrix3d& rotation, const Material& material, Part part) {
  Primitive p;
  p.shape = Shape::kBox;
  p.centre = centre;
  p.radii = half_extents;
  p.rotation = rotation;
  p.material = material;
  p.part = part;
  return p;
}

Eigen::Vector4d KeepSide(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d n = normal.normalized();
  return {n.x(), n.y(), n.z(), -n.dot(point)};
}

void TransformPrimitive(Primitive& p, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  p.centre = pose * p.centre;
  p.p0 = pose * p.p0;
  p.p1 = pose * p.p1;
  p.rotation = r * p.rotation;
  if (p.clip.head<3>().squaredNorm() > 0.0) {
    const Eigen::Vector3d n = r * p.clip.head<3>();
    p.clip = {n.x(), n.y(), n.z(), p.clip.w() - n.dot(pose.translation())};
  }
}

void ScalePrimitive(Primitive& p, double s) {
  p.centre *= s;
  p.p0 *= s;
  p.p1 *= s;
  p.radii *= s;
  p.r0 *= s;
  p.r1 *= s;
  p.clip.w() *= s;
}

namespace {

Eigen::AlignedBox3d SphereBox(const Eigen::Vector3d& c, double r) {
  return {c - Eigen::Vector3d::Constant(r), c + Eigen::Vector3d::Constant(r)};
}

Eigen::AlignedBox3d DiscBox(const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double r) {
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) e[i] = r * std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i]));
  return {c - e, c + e};
}

}  // namespace

Eigen::AlignedBox3d Bounds(const Primitive& p) {
  switch (p.shape) {
    case Shape::kEllipsoid:
    case Shape::kBox: {
      Eigen::Vector3d e;
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d row = p.rotation.row(i).transpose().cwiseProduct(p.radii);
        e[i] = p.shape == Shape::kBox ? row.cwiseAbs().sum() : row.norm();
      }
      return {p.centre - e, p.centre + e};
    }
    case Shape::kRoundCone: {
      Eigen::AlignedBox3d b = SphereBox(p.p0, p.r0);
      return b.extend(SphereBox(p.p1, p.r1));
    }
    case Shape::kCone: {
      const Eigen::Vector3d axis = (p.p1 - p.p0).normalized();
      Eigen::AlignedBox3d b = DiscBox(p.p0, axis, p.r0);
      return b.extend(DiscBox(p.p1, axis, p.r1));
    }
  }
  return {};
}

double Volume(const Primitive& p) {
  const double h = (p.p1 - p.p0).norm();
  const double frustum = kPi * h * (p.r0 * p.r0 + p.r0 * p.r1 + p.r1 * p.r1) / 3.0;
  switch (p.shape) {
    case Shape::kEllipsoid:
      return 4.0 / 3.0 * kPi * p.radii.prod();
    case Shape::kBox:
      return 8.0 * p.radii.prod();
    case Shape::kRoundCone:
      // The end caps are half spheres beyond the frustum; good enough for a centroid.
      return frustum + 2.0 / 3.0 * kPi * (std::pow(p.r0, 3) + std::pow(p.r1, 3));
    case Shape::kCone:
      return frustum;
  }
  return 0.0;
}

uint64_t HashString(std::string_view s) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (const char c : s) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

Material Tinted(const Material& base, double factor) {
  Material m = base;
  m.albedo = (base.albedo * static_cast<float>(factor)).cwiseMin(1.0f);
  return m;
}

}  // namespace tessera::synth::internal
