// Clothes over the torso and limbs: what makes sleeves, trousers, skirts and jackets visible in
// both the depth (thickness, hem lines) and the colour image (skin where the cloth ends).

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/synth/body_internal.h"

namespace tessera::synth::internal {
namespace {

// A shirt's sleeve stands off the arm a little less than its body off the torso.
constexpr double kSleeveUnderEase = 0.003;

struct Chain {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
  std::vector<Part> parts;  // one per segment
};

// Limb segments as round cones: cloth (thicker) from the chain's start over `cover` metres, skin
// beyond, each segment split where the cloth ends.
void AddCoveredChain(const Chain& c, double cover, const Material& cloth, double thickness,
                     const Material& skin, PrimitiveList& out) {
  double walked = 0.0;
  for (size_t i = 0; i + 1 < c.points.size(); ++i) {
    const Eigen::Vector3d& a = c.points[i];
    const Eigen::Vector3d& b = c.points[i + 1];
    const double ra = c.radii[i], rb = c.radii[i + 1];
    const double length = (b - a).norm();
    const double covered = std::clamp(cover - walked, 0.0, length);
    walked += length;
    if (covered >= length - 1e-6) {
      out.push_back(MakeRoundCone(a, ra + thickness, b, rb + thickness, cloth, c.parts[i]));
    } else if (covered <= 1e-6) {
      out.push_back(MakeRoundCone(a, ra, b, rb, skin, c.parts[i]));
    } else {
      const double t = covered / length;
      const Eigen::Vector3d m = a + t * (b - a);
      const double rm = ra + t * (rb - ra);
      out.push_back(MakeRoundCone(a, ra + thickness, m, rm + thickness, cloth, c.parts[i]));
      out.push_back(MakeRoundCone(m, rm, b, rb, skin, c.parts[i]));
    }
  }
}

Material OuterMaterial(const Appearance& a) {
  Material m = a.outer;
  // Knit: a cardigan's texture shows even when the draw gave a smooth material.
  if (a.outer_layer == OuterLayer::kCardigan) m.texture = std::max(m.texture, 0.45f);
  return m;
}

// An open jacket or cardigan panel (side +1 left, -1 right): the ellipsoid minus a wedge at the
// front so that the top shows between the two panels. The panels overlap at the back.
Primitive OuterPanel(const Skeleton& s, double cz, const Eigen::Vector3d& radii, double side,
                     double gap, const Material& m) {
  const Eigen::Vector3d centre = s.Torso({0.0, 0.0, cz});
  Primitive p = MakeEllipsoid(centre, radii, s.torso, m, Part::kTorso);
  const double beta = Deg(30.0);
  const Eigen::Vector3d normal =
      s.torso * Eigen::Vector3d(-std::sin(beta), side * std::cos(beta), 0);
  const Eigen::Vector3d edge = centre + s.torso * Eigen::Vector3d(radii.x(), side * gap, 0.0);
  p.clip = KeepSide(edge, normal);
  return p;
}

void AddOuterTorso(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const double t = OuterThickness(a) + a.top_ease;  // over the shirt, not the skin
  const Material m = OuterMaterial(a);
  const bool jacket = a.outer_layer == OuterLayer::kJacket;
  const double gap = jacket ? a.jacket_opening : 0.055;
  const double bust_front = d.bust_r > 0.0 ? 0.5 * person.shape.chest_depth : 0.0;
  const Eigen::Vector3d chest(std::max(d.chest_radii.x(), bust_front) + t, d.chest_radii.y() + t,
                              d.chest_radii.z() + 0.01);
  // Outer layers hang straight down from the chest, unless cut to follow the waist in.
  const bool fitted = jacket && a.jacket_fitted;
  const Eigen::Vector3d waist(
      (fitted ? d.waist_radii.x() : std::max(d.waist_radii.x(), 0.92 * chest.x() - t)) + t,
      (fitted ? d.waist_radii.y() : std::max(d.waist_radii.y(), 0.93 * d.chest_radii.y())) + t,
      d.waist_radii.z() + 0.01);
  const double hem_z = (jacket ? std::clamp(a.jacket_hem, 0.38, 0.51) : 0.485) * d.stature;
  const double low_cz = d.pelvis_cz + 0.02 * d.stature;
  const double low_rz = low_cz - hem_z;
  const double widen = 1.0 / std::sqrt(1.0 - std::pow(0.02 * d.stature / low_rz, 2.0));
  const Eigen::Vector3d low(std::max(d.pelvis_radii.x(), waist.x() - t) * widen + t,
                            d.pelvis_radii.y() * widen + t, low_rz);
  for (const double side : {1.0, -1.0}) {
    out.push_back(OuterPanel(s, d.chest_cz, chest, side, gap, m));
    out.push_back(OuterPanel(s, d.waist_cz, waist, side, gap, m));
    out.push_back(OuterPanel(s, low_cz, low, side, gap, m));
    const Eigen::Vector3d joint = s.Torso({0.0, side * d.shoulder_y, d.shoulder_z});
    out.push_back(MakeRoundCone(s.Torso({-0.015, 0.0, d.shoulder_z + 0.01}), 1.2 * d.neck_r + t,
                                joint, d.r_upper + t, m, Part::kTorso));
  }
}

void AddBust(const Dims& d, const Skeleton& s, double chest_depth, const Material& top,
             PrimitiveList& out) {
  const double r = d.bust_r;
  const Eigen::Vector3d radii(0.75 * r, r, 0.85 * r);
  const double x = 0.5 * chest_depth - radii.x();
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d c = s.Torso({x, side * 0.55 * d.chest_radii.y(), 0.705 * d.stature});
    out.push_back(MakeEllipsoid(c, radii, s.torso, top, Part::kTorso));
  }
}

bool Seated(const Dims& d, const Skeleton& s) {
  return s.pelvis.z() - 0.5 * (s.knee[0].z() + s.knee[1].z()) < 0.5 * d.thigh;
}

double SkirtDrop(const Dims& d, const Appearance& a) {
  const bool long_skirt = a.lower == LowerGarment::kLongSkirt;
  const double share = long_skirt ? std::clamp(a.trouser_length, 0.8, 0.97)
                                  : std::clamp(a.trouser_length, 0.35, 0.65);
  return share * (d.thigh + d.shin);
}

// A skirt hangs from the hips to the knees and, when long, on down along the shins: one flared
// cone per stretch. Seated, it lies on the thighs instead (AddLegs covers them).
void AddSkirt(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  if (Seated(d, s)) return;
  const Appearance& a = person.appearance;
  const bool long_skirt = a.lower == LowerGarment::kLongSkirt;
  const double drop = SkirtDrop(d, a);
  const Eigen::Vector3d top = s.Torso({0.0, 0.0, d.pelvis_cz - 0.3 * d.pelvis_radii.z()});
  const double r_top = 0.97 * d.pelvis_radii.y() + 0.01;
  const Eigen::Vector3d knees = 0.5 * (s.knee[0] + s.knee[1]);
  const Eigen::Vector3d ankles = 0.5 * (s.ankle[0] + s.ankle[1]);
  const double spread = 0.5 * (s.knee[0] - s.knee[1]).norm() + d.r_knee + 0.03;
  const double r_hem = std::max(r_top * (long_skirt ? 1.3 : 1.2), spread);
  const double to_knee = (top.z() - s.pelvis.z()) + d.thigh;
  const Material& m = a.bottom;
  const double below = std::min(drop - d.thigh, d.shin);
  if (below < 0.03) {
    const Eigen::Vector3d axis = (knees - top).normalized();
    out.push_back(
        MakeCone(top, r_top, top + (to_knee - d.thigh + drop) * axis, r_hem, m, Part::kGarment));
    return;
  }
  const double r_knee = r_top + (r_hem - r_top) * to_knee / (to_knee + below);
  out.push_back(MakeCone(top, r_top, knees, r_knee, m, Part::kGarment));
  const Eigen::Vector3d hem = knees + below * (ankles - knees).normalized();
  out.push_back(MakeCone(knees, r_knee, hem, r_hem, m, Part::kGarment));
}

}  // namespace

void AddTorso(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const Material& top = a.top;
  // Clothes hang looser than the skin the girths measure (the ease of a garment): without it the
  // silhouettes come out narrower than the real SRL test cloud's at the same distance.
  const Eigen::Vector3d ease(a.top_ease, a.top_ease, 0.0);
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d joint = s.Torso({0.0, side * d.shoulder_y, d.shoulder_z});
    out.push_back(MakeRoundCone(s.Torso({-0.015, 0.0, d.shoulder_z + 0.01}), 1.2 * d.neck_r, joint,
                                d.r_upper * 1.05, top, Part::kTorso));
  }
  out.push_back(MakeEllipsoid(s.Torso({0.0, 0.0, d.chest_cz}), d.chest_radii + ease, s.torso, top,
                              Part::kTorso));
  out.push_back(MakeEllipsoid(s.Torso({0.0, 0.0, d.waist_cz}), d.waist_radii + ease, s.torso, top,
                              Part::kTorso));
  out.push_back(MakeEllipsoid(s.Torso({0.0, 0.0, d.pelvis_cz}), d.pelvis_radii, s.torso, a.bottom,
                              Part::kTorso));
  if (d.bust_r > 0.0) AddBust(d, s, person.shape.chest_depth, top, out);
  if (a.lower == LowerGarment::kSkirt || a.lower == LowerGarment::kLongSkirt) {
    AddSkirt(person, d, s, out);
  }
  if (a.outer_layer != OuterLayer::kNone) AddOuterTorso(person, d, s, out);
}

void AddArms(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const double arm = d.upper_arm + d.forearm;
  const bool outer = a.outer_layer != OuterLayer::kNone;
  // The outermost layer's sleeves are the ones seen (docs/accuracy.md, Sleeves between elbow and
  // wrist): a jacket's pushed-up sleeves show the forearm as a shirt's do.
  const double cover = std::clamp(a.sleeve_length, 0.0, 1.0) * arm;
  const Material cloth = outer ? OuterMaterial(a) : a.top;
  // An outer sleeve stands off the shirt's sleeve as the outer layer does off the shirt.
  const double sleeve = std::max(a.top_ease - kSleeveUnderEase, 0.003);
  const double thickness = outer ? OuterThickness(a) + sleeve : sleeve;
  for (size_t i = 0; i < 2; ++i) {
    Chain c;
    c.points = {s.shoulder[i], s.elbow[i], s.wrist[i]};
    c.radii = {d.r_upper, d.r_elbow, d.r_wrist};
    c.parts = {Part::kUpperArm, Part::kForearm};
    AddCoveredChain(c, cover, cloth, thickness, a.skin, out);
    const Eigen::Vector3d axis = s.hand_axis[i];
    const Eigen::Vector3d hint =
        std::abs(axis.x()) > 0.7 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
    const double k = d.stature / 1.75;
    const Eigen::Vector3d radii(0.043 * k, 0.017 * k, 0.5 * d.hand);
    out.push_back(MakeEllipsoid(s.wrist[i] + (0.5 * d.hand - 0.01) * axis, radii,
                                FrameAlong(axis, hint), a.skin, Part::kHand));
  }
}

void AddLegs(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out) {
  const Appearance& a = person.appearance;
  const bool skirt = a.lower == LowerGarment::kSkirt || a.lower == LowerGarment::kLongSkirt;
  const double leg = d.thigh + d.shin;
  double cover = std::clamp(a.trouser_length, 0.0, 1.0) * leg;
  double loose = a.lower == LowerGarment::kShorts ? 0.02 : a.trouser_ease;
  if (skirt) {
    cover = Seated(d, s) ? SkirtDrop(d, a) : 0.0;
    loose = 0.03;
  }
  for (size_t i = 0; i < 2; ++i) {
    Chain c;
    const Eigen::Vector3d calf = s.knee[i] + 0.3 * (s.ankle[i] - s.knee[i]);
    c.points = {s.hip[i], s.knee[i], calf, s.ankle[i]};
    c.radii = {d.r_thigh, d.r_knee, d.r_calf, d.r_ankle};
    c.parts = {Part::kThigh, Part::kShin, Part::kShin};
    AddCoveredChain(c, cover, a.bottom, loose, a.skin, out);
    // Shoes stay flat: on the floor when the ankle is at its standing height.
    const double shoe_h = 0.75 * d.foot_h;
    const Eigen::Matrix3d yaw = RotZ(s.foot_yaw[i]);
    const Eigen::Vector3d centre =
        s.ankle[i] + yaw * Eigen::Vector3d(0.28 * d.foot_len, 0.0, 0.5 * shoe_h - d.foot_h);
    const Eigen::Vector3d half(0.5 * d.foot_len + 0.01, 0.5 * d.foot_w + 0.005, 0.5 * shoe_h);
    out.push_back(MakeBox(centre, half, yaw, a.shoes, Part::kFoot));
  }
}

}  // namespace tessera::synth::internal
