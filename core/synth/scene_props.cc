// Furniture and distractors as primitives. Each prop is built in its own frame (x = its front,
// the way a seated person faces; origin on the floor at the footprint centre) from a private Rng
// seeded by its variant, so a room rebuilds identically from its description alone.

#include <algorithm>
#include <array>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth::internal {
namespace {

using V3 = Eigen::Vector3d;
const Eigen::Matrix3d kIdentity = Eigen::Matrix3d::Identity();

Material Colour(double r, double g, double b, double texture = 0.0, double specular = 0.0) {
  Material m;
  m.albedo = {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
  m.ir_reflectance = static_cast<float>(std::clamp(0.15 + 0.55 * (r + g + b) / 3.0, 0.08, 0.75));
  m.texture = static_cast<float>(texture);
  m.specular = static_cast<float>(specular);
  return m;
}

Material Jitter(Material m, Rng& rng, double amount) {
  const float f = static_cast<float>(1.0 + rng.Uniform(-amount, amount));
  m.albedo = (m.albedo * f).cwiseMin(1.0f);
  return m;
}

Material Wood(Rng& rng) {
  static constexpr std::array<std::array<double, 3>, 5> kWoods{{{0.66, 0.5, 0.33},
                                                                {0.36, 0.23, 0.14},
                                                                {0.5, 0.34, 0.2},
                                                                {0.86, 0.85, 0.82},
                                                                {0.1, 0.1, 0.1}}};
  const auto& w = kWoods[static_cast<size_t>(rng.Index(static_cast<int>(kWoods.size())))];
  return Jitter(Colour(w[0], w[1], w[2], 0.3, 0.15), rng, 0.08);
}

Material Fabric(Rng& rng) {
  static constexpr std::array<std::array<double, 3>, 6> kFabrics{{{0.45, 0.45, 0.47},
                                                                  {0.7, 0.64, 0.52},
                                                                  {0.2, 0.27, 0.45},
                                                                  {0.25, 0.35, 0.22},
                                                                  {0.45, 0.2, 0.15},
                                                                  {0.15, 0.15, 0.16}}};
  const auto& f = kFabrics[static_cast<size_t>(rng.Index(static_cast<int>(kFabrics.size())))];
  return Jitter(Colour(f[0], f[1], f[2], 0.35), rng, 0.1);
}

// Coats look like the jackets people wear, so a coat stand is a hard negative for `jacket`.
Material CoatCloth(Rng& rng) {
  static constexpr std::array<std::array<double, 3>, 7> kCoats{{{0.08, 0.1, 0.2},
                                                                {0.05, 0.05, 0.05},
                                                                {0.35, 0.22, 0.12},
                                                                {0.3, 0.32, 0.2},
                                                                {0.4, 0.4, 0.42},
                                                                {0.65, 0.58, 0.45},
                                                                {0.4, 0.08, 0.08}}};
  const auto& c = kCoats[static_cast<size_t>(rng.Index(static_cast<int>(kCoats.size())))];
  return Jitter(Colour(c[0], c[1], c[2], 0.3, 0.05), rng, 0.1);
}

struct Builder {
  PrimitiveList prims;
  Part part = Part::kFurniture;
  void Box(const V3& centre, const V3& half, const Material& m) {
    prims.push_back(MakeBox(centre, half, kIdentity, m, part));
  }
};

void Chair(Rng& rng, Builder& b) {
  const Material wood = Wood(rng);
  const double seat = 0.46;
  b.Box({0.0, 0.0, seat - 0.02}, {0.22, 0.22, 0.02}, wood);
  for (const double x : {-0.19, 0.19}) {
    for (const double y : {-0.19, 0.19})
      b.Box({x, y, 0.5 * (seat - 0.04)}, {0.018, 0.018, 0.5 * (seat - 0.04)}, wood);
  }
  for (const double y : {-0.19, 0.19}) b.Box({-0.2, y, seat + 0.22}, {0.018, 0.018, 0.22}, wood);
  b.Box({-0.2, 0.0, seat + 0.33}, {0.015, 0.2, 0.1}, wood);
}

void Table(Rng& rng, Builder& b) {
  const Material wood = Wood(rng);
  b.Box({0.0, 0.0, 0.735}, {0.4, 0.6, 0.015}, wood);
  for (const double x : {-0.35, 0.35}) {
    for (const double y : {-0.55, 0.55}) b.Box({x, y, 0.36}, {0.025, 0.025, 0.36}, wood);
  }
}

void Sofa(Rng& rng, Builder& b) {
  const Material cloth = Fabric(rng);
  const Material darker = Tinted(cloth, 0.85);
  b.Box({0.0, 0.0, 0.2}, {0.42, 1.0, 0.18}, darker);
  for (const double y : {-0.42, 0.42}) b.Box({0.04, y, 0.41}, {0.38, 0.41, 0.05}, cloth);
  b.Box({-0.32, 0.0, 0.62}, {0.1, 0.88, 0.24}, cloth);
  for (const double y : {-0.93, 0.93}) b.Box({0.0, y, 0.45}, {0.42, 0.07, 0.17}, darker);
}

void Shelf(Rng& rng, Builder& b) {
  const Material wood = Wood(rng);
  const double h = 1.8;
  for (const double y : {-0.44, 0.44}) b.Box({0.0, y, 0.5 * h}, {0.17, 0.015, 0.5 * h}, wood);
  b.Box({-0.165, 0.0, 0.5 * h}, {0.005, 0.43, 0.5 * h}, Tinted(wood, 0.8));
  for (int i = 0; i < 6; ++i) {
    const double z = 0.03 + i * 0.345;
    b.Box({0.0, 0.0, z}, {0.17, 0.43, 0.012}, wood);
    if (i == 5) break;
    // Books: runs of coloured spines, some gaps.
    double y = -0.42;
    while (y < 0.4) {
      const double w = rng.Uniform(0.015, 0.045);
      const double bh = rng.Uniform(0.16, 0.28);
      if (rng.Bernoulli(0.8)) {
        const double blue = rng.Uniform(0.1, 0.7), green = rng.Uniform(0.1, 0.7);
        const Material book = Colour(rng.Uniform(0.1, 0.8), green, blue, 0.1, 0.2);
        b.Box({0.02, y + w, z + 0.012 + 0.5 * bh}, {0.12, w, 0.5 * bh}, book);
      }
      y += 2.0 * w + 0.002;
    }
  }
}

void Cabinet(Rng& rng, Builder& b) {
  const Material wood = Wood(rng);
  b.Box({0.0, 0.0, 0.44}, {0.22, 0.4, 0.44}, wood);
  b.Box({0.005, 0.0, 0.895}, {0.23, 0.41, 0.015}, Tinted(wood, 0.85));
  const Material metal = Colour(0.7, 0.7, 0.72, 0.0, 0.7);
  for (const double y : {-0.05, 0.05}) b.Box({0.23, y, 0.7}, {0.01, 0.005, 0.05}, metal);
}

void CoatStand(Rng& rng, Builder& b) {
  b.part = Part::kDistractor;
  const Material pole = Rng(rng.Next()).Bernoulli(0.5) ? Colour(0.08, 0.08, 0.08, 0.0, 0.4)
                                                       : Colour(0.4, 0.26, 0.15, 0.25, 0.1);
  b.prims.push_back(MakeCone({0, 0, 0}, 0.24, {0, 0, 0.025}, 0.22, pole, b.part));
  b.prims.push_back(MakeRoundCone({0, 0, 0.02}, 0.02, {0, 0, 1.8}, 0.017, pole, b.part));
  const Material coat = CoatCloth(rng);
  const double top = rng.Uniform(1.5, 1.6);
  const double hem = rng.Uniform(0.75, 1.0);
  const double x = 0.13;
  b.prims.push_back(MakeEllipsoid({x, 0, top}, {0.1, 0.21, 0.08}, kIdentity, coat, b.part));
  b.prims.push_back(MakeCone({x, 0, top}, 0.19, {x + 0.01, 0, hem}, 0.23, coat, b.part));
  for (const double y : {-0.2, 0.2}) {
    b.prims.push_back(MakeRoundCone({x, y, top - 0.03}, 0.055, {x + 0.02, 1.1 * y, top - 0.6}, 0.05,
                                    coat, b.part));
  }
  if (rng.Bernoulli(0.5)) {  // a scarf or bag on another hook
    b.prims.push_back(
        MakeRoundCone({-0.08, 0.05, 1.7}, 0.04, {-0.1, 0.06, 1.25}, 0.05, Fabric(rng), b.part));
  }
}

void Plant(Rng& rng, Builder& b) {
  b.part = Part::kDistractor;
  const Material pot = rng.Bernoulli(0.6) ? Colour(0.62, 0.33, 0.2, 0.2) : Colour(0.85, 0.85, 0.83);
  const double pot_h = rng.Uniform(0.3, 0.45);
  b.prims.push_back(MakeCone({0, 0, 0}, 0.14, {0, 0, pot_h}, 0.2, pot, b.part));
  const double height = rng.Uniform(1.2, 1.7);
  const Material stem = Colour(0.3, 0.22, 0.12, 0.3);
  b.prims.push_back(
      MakeRoundCone({0, 0, pot_h - 0.05}, 0.025, {0, 0, height - 0.15}, 0.012, stem, b.part));
  const double leaf_blue = rng.Uniform(0.08, 0.2), leaf_green = rng.Uniform(0.3, 0.45);
  const Material leaf = Colour(rng.Uniform(0.1, 0.25), leaf_green, leaf_blue, 0.6);
  const int leaves = 6 + rng.Index(5);
  for (int i = 0; i < leaves; ++i) {
    const double a = rng.Uniform(0.0, 2.0 * kPi);
    const double z = rng.Uniform(pot_h + 0.35, height);
    const double out = rng.Uniform(0.05, 0.2) * (1.2 - (z - pot_h) / height);
    const V3 c(out * std::cos(a), out * std::sin(a), z);
    const double rz = rng.Uniform(0.04, 0.08), ry = rng.Uniform(0.07, 0.12);
    const V3 radii(rng.Uniform(0.1, 0.2), ry, rz);
    b.prims.push_back(MakeEllipsoid(c, radii, RotZ(a) * RotY(rng.Uniform(-0.6, 0.6)),
                                    Jitter(leaf, rng, 0.2), b.part));
  }
}

// A shop-window figure: a plain plastic body, which no annotator would count as a person.
void Mannequin(Rng& rng, Builder& b) {
  b.part = Part::kDistractor;
  PersonSpec p;
  p.sex = rng.Bernoulli(0.5) ? Sex::kMale : Sex::kFemale;
  const bool male = p.sex == Sex::kMale;
  p.shape = male ? BodyShape{1.78, 0.4, 0.35, 0.25, 0.98, 0.84}
                 : BodyShape{1.7, 0.36, 0.36, 0.23, 0.88, 0.7};
  const Material plastic =
      rng.Bernoulli(0.5) ? Colour(0.88, 0.86, 0.82, 0.0, 0.35) : Colour(0.82, 0.64, 0.52, 0.0, 0.3);
  Appearance& a = p.appearance;
  a.skin = a.top = a.bottom = a.outer = a.shoes = a.hair = plastic;
  a.hair_style = HairStyle::kBald;
  const BodyModel body = BuildBody(p, BodyPose{}, 0);
  for (Primitive q : body.primitives) {
    q.part = b.part;
    q.instance = 0;
    b.prims.push_back(q);
  }
  b.prims.push_back(
      MakeCone({0, 0, 0}, 0.2, {0, 0, 0.012}, 0.2, Colour(0.2, 0.2, 0.2, 0.0, 0.5), b.part));
}

}  // namespace

Eigen::Vector2d PropHalfExtents(const Prop& prop) {
  Eigen::Vector2d h(0.3, 0.3);
  switch (prop.kind) {
    case PropKind::kChair:
      h = {0.25, 0.25};
      break;
    case PropKind::kTable:
      h = {0.42, 0.62};
      break;
    case PropKind::kSofa:
      h = {0.44, 1.02};
      break;
    case PropKind::kShelf:
      h = {0.18, 0.46};
      break;
    case PropKind::kCabinet:
      h = {0.24, 0.41};
      break;
    case PropKind::kCoatStand:
      h = {0.3, 0.3};
      break;
    case PropKind::kPlant:
      h = {0.28, 0.28};
      break;
    case PropKind::kMannequin:
    case PropKind::kDoll:
      h = {0.22, 0.3};
      break;
  }
  return h * prop.scale;
}

PrimitiveList BuildProp(const Prop& prop) {
  Rng rng(prop.variant);
  Builder b;
  switch (prop.kind) {
    case PropKind::kChair:
      Chair(rng, b);
      break;
    case PropKind::kTable:
      Table(rng, b);
      break;
    case PropKind::kSofa:
      Sofa(rng, b);
      break;
    case PropKind::kShelf:
      Shelf(rng, b);
      break;
    case PropKind::kCabinet:
      Cabinet(rng, b);
      break;
    case PropKind::kCoatStand:
      CoatStand(rng, b);
      break;
    case PropKind::kPlant:
      Plant(rng, b);
      break;
    case PropKind::kMannequin:
    case PropKind::kDoll:
      Mannequin(rng, b);
      break;
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(V3(prop.position.x(), prop.position.y(), 0.0));
  pose.rotate(RotZ(prop.yaw_rad));
  for (Primitive& p : b.prims) {
    if (prop.scale != 1.0) ScalePrimitive(p, prop.scale);
    TransformPrimitive(p, pose);
    p.instance = 0;
  }
  return b.prims;
}

}  // namespace tessera::synth::internal
