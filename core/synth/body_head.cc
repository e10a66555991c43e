// Head, neck, hair and head accessories. Hair lengths are what the long_hair attribute is read
// from, so each style has its own silhouette from the front and from behind.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth::internal {
namespace {

struct HeadFrame {
  Eigen::Vector3d centre;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d radii;
  Eigen::Vector3d At(double x, double y, double z) const {
    return centre + rotation * Eigen::Vector3d(x, y, z);
  }
};

// Top and back of the head down to the hairline: cut by a plane rising from the nape to the
// forehead, so the face (and, through the cut, the head inside) stays visible.
Primitive HairCap(const HeadFrame& h, double thickness, const Material& m) {
  const Eigen::Vector3d& r = h.radii;
  Primitive p = MakeEllipsoid(h.At(-0.01, 0.0, 0.004), r + Eigen::Vector3d::Constant(thickness),
                              h.rotation, m, Part::kHair);
  const Eigen::Vector3d normal = h.rotation * Eigen::Vector3d(-0.95 * r.z(), 0.0, 2.0 * r.x());
  p.clip = KeepSide(h.At(r.x(), 0.0, 0.45 * r.z()), normal);
  return p;
}

// Sides and back of medium or long hair, down to `bottom_z` (head frame) and cut vertically in
// front of the ears.
Primitive HairVolume(const HeadFrame& h, double bottom_z, const Material& m) {
  const Eigen::Vector3d& r = h.radii;
  const double top = r.z() + 0.02;
  const double cz = 0.5 * (top + bottom_z);
  const double rz = 0.5 * (top - bottom_z);
  // Wide enough at the head's equator to enclose the head.
  const double grow = 1.0 / std::sqrt(std::max(0.2, 1.0 - std::pow(cz / rz, 2.0)));
  const Eigen::Vector3d radii((r.x() + 0.02) * grow, (r.y() + 0.022) * grow, rz);
  Primitive p = MakeEllipsoid(h.At(-0.02, 0.0, cz), radii, h.rotation, m, Part::kHair);
  p.clip = KeepSide(h.At(0.3 * r.x(), 0.0, 0.0), h.rotation * Eigen::Vector3d(-1.0, 0.0, 0.12));
  return p;
}

void AddLongHair(const PersonSpec& person, const Dims& d, const Skeleton& s, const HeadFrame& h,
                 PrimitiveList& out) {
  const Material& m = person.appearance.hair;
  const double acromion = 0.818 * d.stature;
  // Long hair reaches at least past the shoulders, whatever the drawn length says.
  const double end_z = std::min(d.stature - person.appearance.hair_length, acromion - 0.03);
  out.push_back(HairCap(h, 0.016, m));
  out.push_back(HairVolume(h, -h.radii.z() - 0.05, m));
  // Strands beside the neck, resting behind the shoulder line.
  const double strand_end = std::max(end_z, acromion - 0.09);
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d p0 = h.At(-0.02, side * (h.radii.y() - 0.005), -0.2 * h.radii.z());
    const Eigen::Vector3d p1 = s.Torso({-0.03, side * (d.neck_r + 0.04), strand_end});
    out.push_back(MakeRoundCone(p0, 0.035, p1, 0.028, m, Part::kHair));
  }
  // The mass of the hair lies over the upper back.
  const Eigen::Vector3d top = h.At(-0.55 * h.radii.x(), 0.0, 0.1 * h.radii.z());
  const double back_x = -std::max(d.chest_radii.x(), d.neck_r + 0.02) - 0.012;
  const Eigen::Vector3d bottom = s.Torso({back_x, 0.0, end_z + 0.03});
  const Eigen::Vector3d axis = bottom - top;
  const Eigen::Vector3d radii(0.028, 0.105 * d.stature / 1.75, 0.5 * axis.norm() + 0.03);
  const Eigen::Vector3d across = s.torso * Eigen::Vector3d(-1.0, 0.0, 0.0);
  out.push_back(
      MakeEllipsoid(0.5 * (top + bottom), radii, FrameAlong(axis, across), m, Part::kHair));
}

void AddHair(const PersonSpec& person, const Dims& d, const Skeleton& s, const HeadFrame& h,
             PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const Material& m = a.hair;
  switch (a.hair_style) {
    case HairStyle::kBald:
      return;
    case HairStyle::kShort:
      out.push_back(HairCap(h, 0.012, m));
      return;
    case HairStyle::kMedium:
      out.push_back(HairCap(h, 0.016, m));
      out.push_back(HairVolume(h, -h.radii.z() - 0.04, m));
      return;
    case HairStyle::kLong:
      AddLongHair(person, d, s, h, out);
      return;
    case HairStyle::kPonytail: {
      out.push_back(HairCap(h, 0.012, m));
      const double length = std::max(a.hair_length, 0.22);
      const Eigen::Vector3d p0 = h.At(-h.radii.x() - 0.005, 0.0, 0.1 * h.radii.z());
      const Eigen::Vector3d p1 = s.Torso({-h.radii.x() - 0.03, 0.0, d.stature - length});
      out.push_back(MakeRoundCone(p0, 0.032, p1, 0.016, m, Part::kHair));
      return;
    }
  }
}

Material HatMaterial(uint64_t hash) {
  static constexpr std::array<std::array<float, 3>, 6> kColours{{{0.05f, 0.05f, 0.06f},
                                                                 {0.08f, 0.12f, 0.3f},
                                                                 {0.45f, 0.07f, 0.06f},
                                                                 {0.5f, 0.5f, 0.48f},
                                                                 {0.2f, 0.28f, 0.15f},
                                                                 {0.75f, 0.72f, 0.65f}}};
  const auto& c = kColours[(hash >> 8) % kColours.size()];
  Material m;
  m.albedo = {c[0], c[1], c[2]};
  m.ir_reflectance = 0.15f + 0.6f * c[0];
  m.texture = 0.35f;
  return m;
}

void AddHat(const PersonSpec& person, const HeadFrame& h, PrimitiveList& out) {
  const uint64_t hash = HashString(person.code);
  const Material m = HatMaterial(hash);
  const Eigen::Vector3d& r = h.radii;
  const bool cap = (hash & 1u) != 0u;
  Primitive crown = MakeEllipsoid(h.At(-0.005, 0.0, 0.01), r + Eigen::Vector3d::Constant(0.022),
                                  h.rotation, m, Part::kAccessory);
  // A beanie sits low at the back; a cap's crown is level.
  const Eigen::Vector3d normal = h.rotation * Eigen::Vector3d(cap ? 0.0 : -0.3, 0.0, 1.0);
  crown.clip = KeepSide(h.At(0.0, 0.0, (cap ? 0.35 : 0.2) * r.z()), normal);
  out.push_back(crown);
  if (!cap) return;
  out.push_back(MakeBox(h.At(r.x() + 0.035, 0.0, 0.42 * r.z()), {0.055, 0.08, 0.004},
                        h.rotation * RotY(Deg(10.0)), m, Part::kAccessory));
}

void AddGlasses(const HeadFrame& h, PrimitiveList& out) {
  Material frame;
  frame.albedo = {0.04f, 0.04f, 0.05f};
  frame.ir_reflectance = 0.3f;
  frame.specular = 0.85f;
  const Eigen::Vector3d& r = h.radii;
  const double z = 0.08 * r.z();
  out.push_back(MakeBox(h.At(r.x() + 0.006, 0.0, z), {0.004, 0.88 * r.y(), 0.021}, h.rotation,
                        frame, Part::kAccessory));
  for (const double side : {1.0, -1.0}) {
    out.push_back(MakeBox(h.At(0.5 * r.x(), side * (r.y() + 0.003), z + 0.005),
                          {0.5 * r.x(), 0.002, 0.003}, h.rotation, frame, Part::kAccessory));
  }
}

}  // namespace

void AddHead(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const HeadFrame h{s.Torso({d.head_cx, 0.0, d.head_cz}), s.torso, d.head_radii};
  out.push_back(MakeRoundCone(s.Torso({-0.005, 0.0, d.shoulder_z - 0.02}), d.neck_r,
                              h.At(-0.01, 0.0, -0.5 * h.radii.z()), 0.95 * d.neck_r, a.skin,
                              Part::kNeck));
  out.push_back(MakeEllipsoid(h.centre, h.radii, h.rotation, a.skin, Part::kHead));
  const double hk = h.radii.x() / 0.098;
  out.push_back(MakeEllipsoid(h.At(0.93 * h.radii.x(), 0.0, -0.22 * h.radii.z()),
                              Eigen::Vector3d(0.02, 0.014, 0.026) * hk, h.rotation, a.skin,
                              Part::kHead));
  AddHair(person, d, s, h, out);
  if (a.hat) AddHat(person, h, out);
  if (a.glasses) AddGlasses(h, out);
}

}  // namespace tessera::synth::internal
