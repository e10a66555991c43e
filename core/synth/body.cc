#include "core/synth/body.h"

#include <algorithm>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth {
namespace internal {
namespace {

// Half width of an ellipse of perimeter `p` whose other half axis is `b` (Ramanujan's perimeter,
// solved by bisection: it is monotonic in the half width).
double HalfWidthFromPerimeter(double p, double b) {
  const auto perimeter = [](double x, double y) {
    return kPi * (3.0 * (x + y) - std::sqrt((3.0 * x + y) * (x + 3.0 * y)));
  };
  double lo = 0.2 * b, hi = 6.0 * b;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (perimeter(mid, b) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Half axes (depth, width) of an ellipse of perimeter `p` with width / depth ratio `q`.
Eigen::Vector2d EllipseFromPerimeter(double p, double q) {
  const double unit = kPi * (3.0 * (q + 1.0) - std::sqrt((3.0 * q + 1.0) * (q + 3.0)));
  const double b = p / unit;
  return {b, q * b};
}

void SetTorsoDims(const PersonSpec& person, Dims& d) {
  const BodyShape& b = person.shape;
  const double s = d.stature;
  const bool female = person.sex == Sex::kFemale;
  // Real torso sections are squarer than ellipses: an ellipse of the measured girth and depth is
  // about 10% too wide.
  const double chest_depth = std::clamp(b.chest_depth, 0.12, 0.45);
  const double chest_half_depth = 0.5 * chest_depth;
  const double chest_half_width =
      0.9 * HalfWidthFromPerimeter(std::clamp(b.chest_circumference, 0.5, 1.6), chest_half_depth);
  // The measured chest depth of a woman includes the bust, which has its own primitives.
  d.chest_radii = {female ? 0.88 * chest_half_depth : chest_half_depth,
                   std::min(chest_half_width, d.shoulder_y + 0.4 * d.r_upper), 0.095 * s};
  d.chest_cz = 0.715 * s;
  if (female) {
    d.bust_r =
        std::clamp(0.05 + 0.25 * (b.chest_circumference - 0.9), 0.038, 0.07) * std::sqrt(s / 1.65);
  }
  const Eigen::Vector2d waist =
      EllipseFromPerimeter(std::clamp(b.waist_circumference, 0.4, 1.6), female ? 1.35 : 1.28);
  d.waist_radii = {waist.x(), 0.95 * waist.y(), 0.075 * s};
  d.waist_cz = 0.615 * s;
  const double hip_width = std::clamp(b.hip_width, 0.2, 0.6);
  d.pelvis_radii = {(female ? 0.345 : 0.33) * hip_width, 0.5 * hip_width, 0.08 * s};
  d.pelvis_cz = 0.535 * s;
  d.hip_y = 0.25 * hip_width;
}

}  // namespace

double OuterThickness(const Appearance& a) {
  switch (a.outer_layer) {
    case OuterLayer::kJacket:
      return a.jacket_thickness;
    case OuterLayer::kCardigan:
      return 0.015;
    case OuterLayer::kNone:
      break;
  }
  return 0.0;
}

Dims MakeDims(const PersonSpec& person) {
  const BodyShape& b = person.shape;
  Dims d;
  const double s = std::clamp(b.stature, 0.3, 2.4);
  const double k = s / 1.75;
  // Heads grow less than bodies: a short adult's head is relatively large.
  const double hk = 0.5 + 0.5 * k;
  d.stature = s;
  d.head_radii = {0.098 * hk, 0.077 * hk, 0.062 * s};
  d.head_cz = s - d.head_radii.z();
  d.head_cx = 0.012 * k;
  const double shoulder_width = std::clamp(b.shoulder_width, 0.15, 0.6);
  d.neck_r = std::clamp(0.145 * shoulder_width, 0.02, 0.075);
  d.r_upper = std::clamp(0.05 * b.chest_circumference, 0.038, 0.068) * std::sqrt(k);
  d.r_elbow = 0.8 * d.r_upper;
  d.r_wrist = 0.56 * d.r_upper;
  d.shoulder_y = 0.5 * shoulder_width - 0.012 * k;
  d.shoulder_z = 0.818 * s - 0.6 * d.r_upper;
  d.upper_arm = 0.186 * s;
  d.forearm = 0.146 * s;
  d.hand = 0.108 * s;
  SetTorsoDims(person, d);
  d.thigh = 0.245 * s;
  d.shin = 0.246 * s;
  d.foot_h = 0.039 * s;
  d.hip_z = d.thigh + d.shin + d.foot_h;
  d.foot_len = 0.15 * s;
  d.foot_w = 0.055 * s;
  const double hip_width = 2.0 * d.pelvis_radii.y();
  d.r_thigh = std::clamp(0.26 * hip_width, 0.05, 0.12) * std::sqrt(k);
  d.r_knee = 0.052 * k;
  d.r_calf = 0.056 * k * std::sqrt(hip_width / 0.35);
  d.r_ankle = 0.034 * k;
  d.stance = person.stance;
  d.stance.feet_apart = std::clamp(d.stance.feet_apart, 0.0, 0.5);
  return d;
}

namespace {

struct LegAngles {
  double hip = 0.0;   // flexion, positive = thigh forward
  double knee = 0.0;  // flexion, positive = shin back
};

// Sagittal gait: the swing leg (hip flexing, cos > 0) bends its knee, the stance leg stays nearly
// straight, and the pelvis height follows from the stance foot being on the floor.
LegAngles GaitAngles(double phase, double stride) {
  return {Deg(25.0) * stride * std::sin(phase),
          stride * (Deg(5.0) + Deg(55.0) * std::pow(std::max(0.0, std::cos(phase)), 2.0))};
}

Eigen::Vector3d SagittalDir(double angle_from_down) {
  return {std::sin(angle_from_down), 0.0, -std::cos(angle_from_down)};
}

// Thighs level on a seat at knee height; on a higher seat they slope down so the feet still
// reach the floor, up to a point (bar stools leave the feet hanging).
double SeatedThighAngle(const Dims& d, double hip_z) {
  const double excess = hip_z - d.foot_h - d.shin;
  if (excess <= 0.0) return Deg(90.0);
  return std::max(Deg(90.0) - std::asin(std::min(1.0, excess / d.thigh)), Deg(70.0));
}

// Standing (`stand` 1; walking 0), each leg swings about its hip so that the feet lie as the
// person's stance and the pose place them, turned out; the body then sinks until the lower foot
// is on the floor again (swung legs reach less far down).
void PlaceFeet(const Dims& d, const BodyPose& pose, double stand, Skeleton& s) {
  if (stand <= 0.0) return;
  std::array<double, 2> rise{};
  for (size_t i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const double half = 0.5 * std::max(d.stance.feet_apart + pose.stance_change, 0.0);
    const Eigen::Vector3d shift(0.5 * side * pose.stagger, side * (half - d.hip_y), 0.0);
    const Eigen::Vector3d leg = s.ankle[i] - s.hip[i];
    const Eigen::Vector3d wanted = leg + stand * shift;
    const Eigen::Matrix3d swing = Eigen::Quaterniond::FromTwoVectors(leg, wanted).matrix();
    s.knee[i] = s.hip[i] + swing * (s.knee[i] - s.hip[i]);
    const double before = s.ankle[i].z();
    s.ankle[i] = s.hip[i] + swing * leg;
    rise[i] = s.ankle[i].z() - before;
    s.foot_yaw[i] = side * stand * d.stance.toe_out;
  }
  const Eigen::Vector3d down(0.0, 0.0, std::min(rise[0], rise[1]));
  s.pelvis -= down;
  for (size_t i = 0; i < 2; ++i) {
    s.hip[i] -= down;
    s.knee[i] -= down;
    s.ankle[i] -= down;
  }
}

void PoseLegs(const Dims& d, const BodyPose& pose, Skeleton& s) {
  const double stride = std::clamp(pose.stride, 0.0, 1.5);
  const double sit = std::clamp(pose.sit, 0.0, 1.0);
  const double leg = d.thigh + d.shin;
  // Bending shifts the hips back over the heels to keep the balance.
  const double shift = 0.09 * std::sin(std::clamp(pose.bend, 0.0, 1.6)) * (1.0 - sit);
  const double lean_legs = std::asin(std::clamp(shift / leg, -0.5, 0.5));
  std::array<LegAngles, 2> a;
  double lowest = 0.0;
  for (size_t i = 0; i < 2; ++i) {
    a[i] = GaitAngles(pose.gait_phase + static_cast<double>(i) * kPi, stride);
    a[i].hip += lean_legs;
    const double z = -(d.thigh * std::cos(a[i].hip) + d.shin * std::cos(a[i].hip - a[i].knee));
    lowest = std::min(lowest, z);
  }
  const double stand_z = d.foot_h - lowest;
  const double seat_z = std::max(pose.seat_height, 0.05) + 0.85 * d.r_thigh;
  const double hip_z = stand_z + sit * (seat_z - stand_z);
  s.pelvis = {-shift, 0.0, hip_z};
  for (size_t i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    s.hip[i] = s.pelvis + Eigen::Vector3d(0.0, side * d.hip_y, 0.0);
    const double hip = a[i].hip + sit * (SeatedThighAngle(d, seat_z) - a[i].hip);
    s.knee[i] = s.hip[i] + d.thigh * SagittalDir(hip);
    if (sit <= 0.0) {
      s.ankle[i] = s.knee[i] + d.shin * SagittalDir(a[i].hip - a[i].knee);
      continue;
    }
    // Seated feet rest on the floor in front of the knees, or hang when the seat is high.
    const double drop = s.knee[i].z() - d.foot_h;
    const double shin_angle = drop < d.shin ? std::acos(std::max(drop, 0.0) / d.shin) : 0.0;
    s.ankle[i] = s.knee[i] + d.shin * SagittalDir(shin_angle);
  }
  if (sit <= 0.0) PlaceFeet(d, pose, 1.0 - std::min(stride, 1.0), s);
}

// Arms hang slightly away from the body so that the hands clear the hips (and a jacket).
double RestAbduction(const Dims& d, double outer) {
  const double clear = d.pelvis_radii.y() + d.r_wrist + 0.015 + 2.0 * outer - d.shoulder_y;
  const double drop = d.shoulder_z - d.hip_z;
  return std::max(Deg(4.0), std::atan2(clear, drop)) + Deg(1.0);
}

Eigen::Vector3d BendTowardsFront(const Eigen::Vector3d& u, double angle) {
  Eigen::Vector3d n = Eigen::Vector3d::UnitX() - u.x() * u;
  if (n.norm() < 1e-6) n = Eigen::Vector3d::UnitZ();
  n.normalize();
  return (std::cos(angle) * u + std::sin(angle) * n).normalized();
}

void PoseArms(const Dims& d, const BodyPose& pose, double outer, Skeleton& s) {
  const double stride = std::clamp(pose.stride, 0.0, 1.5);
  const double sit = std::clamp(pose.sit, 0.0, 1.0);
  const double abduction = RestAbduction(d, outer);
  for (size_t i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;
    const double leg_phase = pose.gait_phase + static_cast<double>(i) * kPi;
    // Counter-phase: an arm swings forward while the leg of its side swings back.
    double swing = -Deg(20.0) * stride * std::sin(leg_phase);
    double elbow = Deg(10.0) + Deg(15.0) * stride * std::max(0.0, -std::sin(leg_phase));
    swing += sit * (Deg(22.0) - swing);
    elbow += sit * (Deg(70.0) - elbow);
    // Hanging arms follow gravity, not the torso: the body frame, not the torso frame.
    Eigen::Vector3d u = RotX(side * abduction) * RotY(-swing) * Eigen::Vector3d(0.0, 0.0, -1.0);
    Eigen::Vector3d f = BendTowardsFront(u, elbow);
    const bool gesturing = pose.gesture != Gesture::kNone && (i == 1) == pose.gesture_right;
    if (gesturing) {
      switch (pose.gesture) {
        case Gesture::kRaiseHand:
          u = s.torso * Eigen::Vector3d(0.0, side * 0.17, 1.0).normalized();
          f = u;
          break;
        case Gesture::kPoint:
          u = s.torso * Eigen::Vector3d(1.0, -side * 0.1, 0.06).normalized();
          f = u;
          break;
        case Gesture::kWave: {
          u = s.torso * Eigen::Vector3d(0.2, side * 0.94, 0.34).normalized();
          const double osc = Deg(25.0) * std::sin(pose.gesture_phase);
          f = s.torso * Eigen::Vector3d(0.12, side * std::sin(osc), std::cos(osc)).normalized();
          break;
        }
        case Gesture::kNone:
          break;
      }
    }
    s.shoulder[i] = s.Torso({0.0, side * d.shoulder_y, d.shoulder_z});
    s.elbow[i] = s.shoulder[i] + d.upper_arm * u;
    s.wrist[i] = s.elbow[i] + d.forearm * f;
    s.hand_axis[i] = f;
  }
}

Eigen::Vector3d PrimitiveCentre(const Primitive& p) {
  return p.shape == Shape::kRoundCone || p.shape == Shape::kCone ? 0.5 * (p.p0 + p.p1) : p.centre;
}

// Patterns are drawn in the wearer's coordinates (GarmentPattern): the origin is the standing
// floor point under the pelvis, carried with the torso as it leans or sits.
void SetPatternFrames(const Eigen::Isometry3d& world, const Skeleton& s,
                      PrimitiveList& primitives) {
  const Eigen::Matrix3d axes = world.linear() * s.torso;
  const Eigen::Vector3d origin = world * s.Torso(Eigen::Vector3d::Zero());
  for (Primitive& p : primitives) {
    GarmentPattern& g = p.material.pattern;
    if (g.kind == Pattern::kPlain) continue;
    g.origin = origin;
    g.forward = axes.col(0);
    g.lateral = axes.col(1);
    g.up = axes.col(2);
  }
}

}  // namespace

Skeleton PoseSkeleton(const Dims& d, const BodyPose& pose, double outer_thickness) {
  Skeleton s;
  s.hip_z0 = d.hip_z;
  PoseLegs(d, pose, s);
  const double sit = std::clamp(pose.sit, 0.0, 1.0);
  // Walkers lean into the step; people sitting down or getting up lean forward half way.
  const double lean =
      pose.bend + Deg(4.0) * std::clamp(pose.stride, 0.0, 1.5) + Deg(20.0) * std::sin(kPi * sit);
  s.torso = RotY(lean);
  PoseArms(d, pose, outer_thickness, s);
  return s;
}

}  // namespace internal

// Pose semantics beyond body.h: standing, `position` is the point between the feet; seated
// (sit = 1) the hips stay above `position` (a seat's position) and the feet move forward.
BodyModel BuildBody(const PersonSpec& person, const BodyPose& pose, uint16_t instance) {
  using namespace internal;
  const Dims d = MakeDims(person);
  const Skeleton s = PoseSkeleton(d, pose, OuterThickness(person.appearance));
  BodyModel body;
  AddTorso(person, d, s, body.primitives);
  AddArms(person, d, s, body.primitives);
  AddLegs(person, d, s, body.primitives);
  AddHead(person, d, s, body.primitives);

  Eigen::Isometry3d world = Eigen::Isometry3d::Identity();
  world.translate(Eigen::Vector3d(pose.position.x(), pose.position.y(), 0.0));
  world.rotate(RotZ(pose.heading_rad));
  double top = -1e9, volume = 0.0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  Eigen::Vector3d head_centre = Eigen::Vector3d::Zero();
  for (Primitive& p : body.primitives) {
    TransformPrimitive(p, world);
    p.instance = instance;
    if (p.part == Part::kHead || p.part == Part::kHair ||
        (p.part == Part::kAccessory && p.shape != Shape::kBox)) {
      top = std::max(top, Bounds(p).max().z());
    }
    if (p.part == Part::kHead && head_centre.isZero()) head_centre = p.centre;
    const double v = Volume(p);
    volume += v;
    weighted += v * PrimitiveCentre(p);
  }
  SetPatternFrames(world, s, body.primitives);
  body.head_top = {head_centre.x(), head_centre.y(), top};
  body.centroid = volume > 0.0 ? Eigen::Vector3d(weighted / volume) : Eigen::Vector3d::Zero();
  for (size_t i = 0; i < 2; ++i) {
    const Eigen::Vector3d hand = s.wrist[i] + 0.45 * d.hand * s.hand_axis[i];
    body.hands.push_back({i == 0 ? "left" : "right", world * hand});
  }
  return body;
}

}  // namespace tessera::synth
