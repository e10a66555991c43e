#include "core/synth/body.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace tessera::synth {
namespace {

PersonSpec Person(Sex sex) {
  PersonSpec p;
  p.code = sex == Sex::kMale ? "test_m" : "test_f";
  p.sex = sex;
  p.shape = sex == Sex::kMale ? BodyShape{1.78, 0.41, 0.345, 0.25, 1.0, 0.88}
                              : BodyShape{1.65, 0.365, 0.37, 0.235, 0.92, 0.75};
  Appearance& a = p.appearance;
  a.skin.albedo = {0.8f, 0.6f, 0.5f};
  a.top.albedo = {0.1f, 0.2f, 0.7f};
  a.bottom.albedo = {0.2f, 0.2f, 0.2f};
  a.outer.albedo = {0.3f, 0.35f, 0.2f};
  a.hair.albedo = {0.1f, 0.07f, 0.05f};
  a.shoes.albedo = {0.05f, 0.05f, 0.05f};
  a.hair_style = HairStyle::kShort;
  return p;
}

bool SameColour(const Material& a, const Material& b) { return a.albedo.isApprox(b.albedo); }

// Axis-aligned bounds of a primitive (clip ignored), enough for extents along the world axes.
Eigen::AlignedBox3d Bounds(const Primitive& p) {
  if (p.shape == Shape::kRoundCone || p.shape == Shape::kCone) {
    Eigen::AlignedBox3d b(p.p0 - Eigen::Vector3d::Constant(p.r0),
                          p.p0 + Eigen::Vector3d::Constant(p.r0));
    return b.extend(Eigen::AlignedBox3d(p.p1 - Eigen::Vector3d::Constant(p.r1),
                                        p.p1 + Eigen::Vector3d::Constant(p.r1)));
  }
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d row = p.rotation.row(i).transpose().cwiseProduct(p.radii);
    e[i] = p.shape == Shape::kBox ? row.cwiseAbs().sum() : row.norm();
  }
  return {p.centre - e, p.centre + e};
}

// Lowest point of an ellipsoid's surface that its clip plane keeps, by sampling.
double LowestKept(const Primitive& p) {
  double z = 1e9;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j < 60; ++j) {
      const double theta = std::numbers::pi * i / 60.0, phi = 2.0 * std::numbers::pi * j / 60.0;
      const Eigen::Vector3d unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                 std::cos(theta));
      const Eigen::Vector3d x = p.centre + p.rotation * unit.cwiseProduct(p.radii);
      if (p.clip.head<3>().dot(x) + p.clip.w() >= 0.0) z = std::min(z, x.z());
    }
  }
  return z;
}

double MinZ(const PrimitiveList& prims, Part part) {
  double z = 1e9;
  for (const Primitive& p : prims) {
    if (p.part != part) continue;
    z = std::min(z, p.shape == Shape::kEllipsoid ? LowestKept(p) : Bounds(p).min().z());
  }
  return z;
}

// Half width (world y) of the ellipsoids of `part` whose centre is within 4 cm of height `z`.
double HalfWidthAt(const PrimitiveList& prims, double z, Part part) {
  double w = 0.0;
  for (const Primitive& p : prims) {
    if (p.part != part || p.shape != Shape::kEllipsoid || std::abs(p.centre.z() - z) > 0.04)
      continue;
    w = std::max(w, Bounds(p).max().y());
  }
  return w;
}

TEST(Body, StandingHeadTopIsStatureAndFeetAreOnTheFloor) {
  for (const Sex sex : {Sex::kFemale, Sex::kMale}) {
    const PersonSpec p = Person(sex);
    const BodyModel b = BuildBody(p, BodyPose{}, 3);
    EXPECT_NEAR(b.head_top.z(), p.shape.stature, 0.02);
    EXPECT_NEAR(MinZ(b.primitives, Part::kFoot), 0.0, 1e-6);
    for (const Primitive& q : b.primitives) {
      EXPECT_EQ(q.instance, 3);
      EXPECT_GE(Bounds(q).min().z(), -1e-6);
    }
    EXPECT_GT(b.centroid.z(), 0.45 * p.shape.stature);
    EXPECT_LT(b.centroid.z(), 0.65 * p.shape.stature);
  }
}

// A pattern's frame is the wearer's: its origin the floor under the pelvis, moved and turned with
// the body, so stripes stay on the garment as the person walks.
TEST(Body, PatternsMoveWithTheWearer) {
  PersonSpec p = Person(Sex::kMale);
  p.appearance.top.pattern.kind = Pattern::kHorizontalStripes;
  BodyPose pose;
  pose.position = {2.0, -0.5};
  pose.heading_rad = std::numbers::pi / 2.0;
  int patterned = 0;
  for (const Primitive& q : BuildBody(p, pose, 1).primitives) {
    const GarmentPattern& g = q.material.pattern;
    if (g.kind == Pattern::kPlain) continue;
    ++patterned;
    EXPECT_NEAR(g.origin.x(), 2.0, 0.05);
    EXPECT_NEAR(g.origin.y(), -0.5, 0.05);
    EXPECT_NEAR(g.origin.z(), 0.0, 0.05);
    EXPECT_NEAR(g.forward.y(), 1.0, 0.01);  // facing +y after a quarter turn
    EXPECT_NEAR(g.lateral.x(), -1.0, 0.01);
    EXPECT_NEAR(g.up.z(), 1.0, 0.01);
  }
  EXPECT_GT(patterned, 3);  // the torso and both sleeves
}

TEST(Body, WalkingKeepsAFootOnTheFloor) {
  const PersonSpec p = Person(Sex::kMale);
  BodyPose pose;
  pose.stride = 1.0;
  double max_lift = 0.0;
  for (int i = 0; i < 16; ++i) {
    pose.gait_phase = i * std::numbers::pi / 8.0;
    const BodyModel b = BuildBody(p, pose, 1);
    EXPECT_NEAR(MinZ(b.primitives, Part::kFoot), 0.0, 1e-6) << "phase " << pose.gait_phase;
    double top = 0.0;
    for (const Primitive& q : b.primitives) {
      if (q.part == Part::kFoot) top = std::max(top, Bounds(q).min().z());
    }
    max_lift = std::max(max_lift, top);
  }
  EXPECT_GT(max_lift, 0.02);  // the swing foot leaves the floor
}

std::vector<const Primitive*> Feet(const PrimitiveList& prims) {
  std::vector<const Primitive*> feet;
  for (const Primitive& q : prims) {
    if (q.part == Part::kFoot) feet.push_back(&q);
  }
  return feet;
}

// Standing, the feet lie as the person's stance and the pose's re-planting put them, turned out,
// on the floor; walking, the gait places them.
TEST(Body, StandingFeetFollowTheStance) {
  PersonSpec p = Person(Sex::kMale);
  p.stance = {0.26, 10.0 * std::numbers::pi / 180.0};
  BodyPose pose;
  pose.stance_change = -0.02;
  pose.stagger = 0.08;
  const BodyModel b = BuildBody(p, pose, 1);
  const auto feet = Feet(b.primitives);
  ASSERT_EQ(feet.size(), 2u);
  const Primitive& left = *feet[0];
  const Primitive& right = *feet[1];
  EXPECT_NEAR(std::atan2(left.rotation(1, 0), left.rotation(0, 0)), p.stance.toe_out, 1e-9);
  EXPECT_NEAR(std::atan2(right.rotation(1, 0), right.rotation(0, 0)), -p.stance.toe_out, 1e-9);
  // A foot's centre lies ahead of its ankle along the turned foot.
  const double ahead = 0.28 * 0.15 * p.shape.stature;
  const double toes_out = 2.0 * ahead * std::sin(p.stance.toe_out);
  EXPECT_NEAR(left.centre.y() - right.centre.y(), 0.24 + toes_out, 0.002);
  EXPECT_NEAR(left.centre.x() - right.centre.x(), 0.08, 0.002);
  EXPECT_NEAR(MinZ(b.primitives, Part::kFoot), 0.0, 1e-4);
  for (const Primitive& q : b.primitives) EXPECT_GE(Bounds(q).min().z(), -1e-6);

  pose.stride = 1.0;
  pose.gait_phase = std::numbers::pi / 2.0;
  PersonSpec narrow = p;
  narrow.stance.feet_apart = 0.08;
  const BodyModel walker = BuildBody(p, pose, 1);
  const BodyModel narrow_walker = BuildBody(narrow, pose, 1);
  const auto walking = Feet(walker.primitives);
  const auto walking_narrow = Feet(narrow_walker.primitives);
  EXPECT_NEAR(walking[0]->centre.y(), walking_narrow[0]->centre.y(), 1e-12);
  EXPECT_NEAR(std::atan2(walking[0]->rotation(1, 0), walking[0]->rotation(0, 0)), 0.0, 1e-12);
}

TEST(Body, ShouldersAgainstHipsDifferBySex) {
  const auto ratios = [](Sex sex) {
    const PersonSpec p = Person(sex);
    const BodyModel b = BuildBody(p, BodyPose{}, 1);
    double shoulders = 0.0;
    for (const Primitive& q : b.primitives) {
      if (q.part == Part::kUpperArm) shoulders = std::max(shoulders, Bounds(q).max().y());
    }
    const double s = p.shape.stature;
    const double hips = HalfWidthAt(b.primitives, 0.535 * s, Part::kTorso);
    const double waist = HalfWidthAt(b.primitives, 0.615 * s, Part::kTorso);
    return Eigen::Vector2d(shoulders / hips, waist / hips);
  };
  const Eigen::Vector2d male = ratios(Sex::kMale), female = ratios(Sex::kFemale);
  EXPECT_GT(male.x(), female.x() + 0.1);
  EXPECT_GT(male.y(), female.y() + 0.05);
  EXPECT_LT(female.y(), 0.85);  // a waist
}

TEST(Body, ShortSleevesShowSkinOnTheForearms) {
  PersonSpec p = Person(Sex::kFemale);
  const auto forearm_skin = [&](double sleeve) {
    p.appearance.sleeve_length = sleeve;
    const BodyModel b = BuildBody(p, BodyPose{}, 1);
    int skin = 0, cloth = 0;
    for (const Primitive& q : b.primitives) {
      if (q.part != Part::kForearm) continue;
      (SameColour(q.material, p.appearance.skin) ? skin : cloth)++;
    }
    return std::make_pair(skin, cloth);
  };
  EXPECT_EQ(forearm_skin(0.3), std::make_pair(2, 0));
  EXPECT_EQ(forearm_skin(1.0), std::make_pair(0, 2));
  const auto three_quarter = forearm_skin(0.75);
  EXPECT_EQ(three_quarter.first, 2);  // each forearm split: cloth then skin
  EXPECT_EQ(three_quarter.second, 2);
}

// A jacket's pushed-up sleeves leave the forearm bare as a shirt's do (docs/accuracy.md, Sleeves
// between elbow and wrist).
TEST(Body, AJacketsPushedUpSleevesShowTheForearm) {
  PersonSpec p = Person(Sex::kMale);
  p.appearance.outer_layer = OuterLayer::kJacket;
  const auto forearm = [&](double sleeve) {
    p.appearance.sleeve_length = sleeve;
    int skin = 0, jacket = 0;
    for (const Primitive& q : BuildBody(p, BodyPose{}, 1).primitives) {
      if (q.part != Part::kForearm) continue;
      skin += SameColour(q.material, p.appearance.skin);
      jacket += SameColour(q.material, p.appearance.outer);
    }
    return std::make_pair(skin, jacket);
  };
  EXPECT_EQ(forearm(1.0), std::make_pair(0, 2));
  EXPECT_EQ(forearm(0.7), std::make_pair(2, 2));
}

TEST(Body, ShortsShowSkinOnTheShinsAndSkirtsAreGarments) {
  PersonSpec p = Person(Sex::kFemale);
  p.appearance.lower = LowerGarment::kShorts;
  p.appearance.trouser_length = 0.35;
  BodyModel b = BuildBody(p, BodyPose{}, 1);
  for (const Primitive& q : b.primitives) {
    if (q.part == Part::kShin) {
      EXPECT_TRUE(SameColour(q.material, p.appearance.skin));
    }
  }
  p.appearance.lower = LowerGarment::kSkirt;
  p.appearance.trouser_length = 0.5;
  b = BuildBody(p, BodyPose{}, 1);
  int skirts = 0;
  for (const Primitive& q : b.primitives) {
    if (q.part != Part::kGarment) continue;
    ++skirts;
    EXPECT_EQ(q.shape, Shape::kCone);
    EXPECT_TRUE(SameColour(q.material, p.appearance.bottom));
    EXPECT_GT(std::min(q.p0.z(), q.p1.z()), 0.25 * p.shape.stature);  // ends about the knee
  }
  EXPECT_GE(skirts, 1);
}

TEST(Body, LongHairReachesBelowTheShouldersShortHairDoesNot) {
  PersonSpec p = Person(Sex::kFemale);
  const double shoulder = 0.818 * p.shape.stature;
  p.appearance.hair_style = HairStyle::kLong;
  p.appearance.hair_length = 0.45;
  EXPECT_LT(MinZ(BuildBody(p, BodyPose{}, 1).primitives, Part::kHair), shoulder - 0.1);
  p.appearance.hair_style = HairStyle::kShort;
  EXPECT_GT(MinZ(BuildBody(p, BodyPose{}, 1).primitives, Part::kHair), shoulder + 0.1);
  p.appearance.hair_style = HairStyle::kBald;
  EXPECT_EQ(MinZ(BuildBody(p, BodyPose{}, 1).primitives, Part::kHair), 1e9);
}

// A blazer or rain jacket stands off the shirt by a centimetre, a padded one by several, and the
// sleeves follow the torso.
TEST(Body, AJacketsThicknessShowsOnTheTorsoAndTheSleeves) {
  PersonSpec p = Person(Sex::kMale);
  p.appearance.outer_layer = OuterLayer::kJacket;
  const auto widths = [&](double thickness) {
    p.appearance.jacket_thickness = thickness;
    const BodyModel b = BuildBody(p, BodyPose{}, 1);
    double arm = 0.0;
    for (const Primitive& q : b.primitives) {
      if (q.part == Part::kUpperArm) arm = std::max(arm, Bounds(q).max().y());
    }
    return std::pair{HalfWidthAt(b.primitives, 0.715 * p.shape.stature, Part::kTorso), arm};
  };
  const auto [light_torso, light_arm] = widths(0.008);
  const auto [padded_torso, padded_arm] = widths(0.035);
  EXPECT_NEAR(padded_torso - light_torso, 0.027, 0.004);
  EXPECT_GT(padded_arm - light_arm, 0.02);
}

TEST(Body, AFittedJacketFollowsTheWaistIn) {
  PersonSpec p = Person(Sex::kFemale);
  p.appearance.outer_layer = OuterLayer::kJacket;
  p.appearance.jacket_thickness = 0.01;
  const auto waist_half_width = [&](bool fitted) {
    p.appearance.jacket_fitted = fitted;
    const BodyModel b = BuildBody(p, BodyPose{}, 1);
    double w = 0.0;
    for (const Primitive& q : b.primitives) {
      if (SameColour(q.material, p.appearance.outer) && q.shape == Shape::kEllipsoid &&
          std::abs(q.centre.z() - 0.62 * p.shape.stature) < 0.05) {
        w = std::max(w, q.radii.y());
      }
    }
    return w;
  };
  EXPECT_LT(waist_half_width(true), waist_half_width(false) - 0.005);
}

TEST(Body, JacketIsAThickOpenLayerOverTheTorso) {
  PersonSpec p = Person(Sex::kMale);
  const auto torso_half_width = [&]() {
    const BodyModel b = BuildBody(p, BodyPose{}, 1);
    return HalfWidthAt(b.primitives, 0.715 * p.shape.stature, Part::kTorso);
  };
  const double plain = torso_half_width();
  p.appearance.outer_layer = OuterLayer::kJacket;
  const double jacket = torso_half_width();
  EXPECT_GT(jacket - plain, 0.025);
  const BodyModel b = BuildBody(p, BodyPose{}, 1);
  int panels = 0;
  double lowest = 1e9;
  for (const Primitive& q : b.primitives) {
    if (!SameColour(q.material, p.appearance.outer) || q.shape != Shape::kEllipsoid) continue;
    ++panels;
    EXPECT_GT(q.clip.head<3>().norm(), 0.5);  // open at the front
    // The front centre of the torso is clipped away: the shirt shows between the panels.
    const Eigen::Vector3d front(q.centre.x() + q.radii.x(), 0.0, q.centre.z());
    EXPECT_LT(q.clip.head<3>().dot(front) + q.clip.w(), 0.0);
    lowest = std::min(lowest, Bounds(q).min().z());
  }
  EXPECT_EQ(panels, 6);
  EXPECT_LT(lowest, 0.47 * p.shape.stature);  // to the upper thigh
}

TEST(Body, RaisedHandIsAboveTheHead) {
  const PersonSpec p = Person(Sex::kFemale);
  BodyPose pose;
  pose.gesture = Gesture::kRaiseHand;
  pose.gesture_right = true;
  const BodyModel b = BuildBody(p, pose, 1);
  ASSERT_EQ(b.hands.size(), 2u);
  EXPECT_EQ(b.hands[0].side, "left");
  EXPECT_EQ(b.hands[1].side, "right");
  EXPECT_GT(b.hands[1].world.z(), b.head_top.z());
  EXPECT_LT(b.hands[0].world.z(), 0.6 * p.shape.stature);
  EXPECT_LT(b.hands[1].world.y(), 0.0);  // right is -y when facing +x
}

TEST(Body, PointingHandIsForwardAlongTheHeading) {
  const PersonSpec p = Person(Sex::kMale);
  BodyPose pose;
  pose.position = {2.0, 1.0};
  pose.heading_rad = std::numbers::pi / 2.0;  // facing +y
  pose.gesture = Gesture::kPoint;
  const BodyModel b = BuildBody(p, pose, 1);
  EXPECT_GT(b.hands[1].world.y() - 1.0, 0.5);
  EXPECT_NEAR(b.hands[1].world.z(), 0.8 * p.shape.stature, 0.1);
}

TEST(Body, SittingPutsTheThighsLevelAtTheSeat) {
  const PersonSpec p = Person(Sex::kMale);
  BodyPose pose;
  pose.sit = 1.0;
  pose.seat_height = 0.45;
  const BodyModel b = BuildBody(p, pose, 1);
  for (const Primitive& q : b.primitives) {
    if (q.part != Part::kThigh) continue;
    EXPECT_NEAR(q.p0.z(), q.p1.z(), 0.03);
    EXPECT_NEAR(q.p0.z(), 0.45 + 0.08, 0.04);
  }
  EXPECT_NEAR(MinZ(b.primitives, Part::kFoot), 0.0, 0.01);
  EXPECT_LT(b.head_top.z(), p.shape.stature - 0.3);
}

TEST(Body, BendingPitchesTheHeadForward) {
  const PersonSpec p = Person(Sex::kMale);
  BodyPose pose;
  pose.bend = 1.2;
  const BodyModel b = BuildBody(p, pose, 1);
  EXPECT_GT(b.head_top.x(), 0.3);
  EXPECT_LT(b.head_top.z(), p.shape.stature - 0.3);
}

TEST(Body, GlassesAreInFrontOfTheFace) {
  PersonSpec p = Person(Sex::kMale);
  p.appearance.glasses = true;
  BodyPose pose;
  pose.heading_rad = std::numbers::pi;  // facing the sensor from +x
  pose.position = {3.0, 0.0};
  const BodyModel b = BuildBody(p, pose, 1);
  int glasses = 0;
  for (const Primitive& q : b.primitives) {
    if (q.part != Part::kAccessory) continue;
    ++glasses;
    EXPECT_GT(q.material.specular, 0.5f);
    EXPECT_LT(q.centre.x(), b.head_top.x() + 0.01);
  }
  EXPECT_EQ(glasses, 3);
}

}  // namespace
}  // namespace tessera::synth
