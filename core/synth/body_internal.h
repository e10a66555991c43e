#pragma once

// Private to core/synth: primitive builders shared by body*.cc and scene*.cc, the skeleton that
// body.cc poses and body_dress.cc dresses, and the angle and step helpers every part shares.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "core/synth/body.h"
#include "core/synth/motion.h"
#include "core/synth/person.h"
#include "core/synth/primitives.h"
#include "core/synth/scene.h"

namespace tessera::synth::internal {

constexpr double kPi = 3.14159265358979323846;
inline double Deg(double deg) { return deg * kPi / 180.0; }
// The motion planners' simulation step; frames are sampled from it.
constexpr double kDt = 1.0 / 30.0;
inline Eigen::Vector2d Dir(double a) { return {std::cos(a), std::sin(a)}; }
inline double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

Eigen::Matrix3d RotX(double a);
Eigen::Matrix3d RotY(double a);
Eigen::Matrix3d RotZ(double a);
// A rotation whose third column is `axis` (normalised); the first column is as close to `hint`
// as possible, so flat things (hands, hair sheets) lie the way the caller wants.
Eigen::Matrix3d FrameAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& hint);

Primitive MakeEllipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii,
                        const Eigen::Matrix3d& rotation, const Material& material, Part part);
Primitive MakeRoundCone(const Eigen::Vector3d& p0, double r0, const Eigen::Vector3d& p1, double r1,
                        const Material& material, Part part);
Primitive MakeCone(const Eigen::Vector3d& p0, double r0, const Eigen::Vector3d& p1, double r1,
                   const Material& material, Part part);
Primitive MakeBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents,
                  const Eigen::Matrix3d& rotation, const Material& material, Part part);
// Clip plane keeping the side of `point` that `normal` points to.
Eigen::Vector4d KeepSide(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

// Moves a primitive (and its clip plane) by a rigid transform.
void TransformPrimitive(Primitive& p, const Eigen::Isometry3d& pose);
// Scales a primitive about the origin (dolls).
void ScalePrimitive(Primitive& p, double s);

// Axis-aligned bounds of a primitive, ignoring its clip plane.
Eigen::AlignedBox3d Bounds(const Primitive& p);
double Volume(const Primitive& p);

// Stable across compilers and runs, unlike std::hash: seeds deterministic details.
uint64_t HashString(std::string_view s);
Material Tinted(const Material& base, double factor);

// Segment lengths and girths of one body, metres, all derived from BodyShape.
struct Dims {
  double stature = 1.75;
  Eigen::Vector3d head_radii{0.1, 0.078, 0.108};
  double head_cz = 0.0, head_cx = 0.0;
  double neck_r = 0.055;
  double shoulder_y = 0.18, shoulder_z = 1.4;  // shoulder joint centre
  double upper_arm = 0.32, forearm = 0.25, hand = 0.19;
  double r_upper = 0.05, r_elbow = 0.04, r_wrist = 0.028;
  Eigen::Vector3d chest_radii, waist_radii, pelvis_radii;  // x depth, y width, z height
  double chest_cz = 0.0, waist_cz = 0.0, pelvis_cz = 0.0;
  double bust_r = 0.0;                // 0: none
  double hip_y = 0.09, hip_z = 0.93;  // hip joint centre, standing
  double thigh = 0.43, shin = 0.43, foot_h = 0.07, foot_len = 0.26, foot_w = 0.1;
  double r_thigh = 0.09, r_knee = 0.052, r_calf = 0.056, r_ankle = 0.035;
  Stance stance;  // the person's, feet_apart clamped
};
Dims MakeDims(const PersonSpec& person);

// Joint positions of a posed body in the body frame (origin on the floor at the pose's position,
// x forward, z up). Index 0 is the left side, 1 the right.
struct Skeleton {
  Eigen::Vector3d pelvis;  // midpoint of the hip joints
  Eigen::Matrix3d torso = Eigen::Matrix3d::Identity();
  double hip_z0 = 0.93;  // standing hip height: torso points are given at standing heights
  std::array<Eigen::Vector3d, 2> shoulder, elbow, wrist, hip, knee, ankle;
  std::array<Eigen::Vector3d, 2> hand_axis;  // wrist to fingertips, unit
  std::array<double, 2> foot_yaw{0.0, 0.0};  // about z, positive turns the toes to the left

  // A point of the upright standing torso (head, chest, hair) moved with the pelvis and torso.
  Eigen::Vector3d Torso(const Eigen::Vector3d& standing) const {
    return pelvis + torso * (standing - Eigen::Vector3d(0.0, 0.0, hip_z0));
  }
};
Skeleton PoseSkeleton(const Dims& d, const BodyPose& pose, double outer_thickness);

// Dressing: each appends primitives in the body frame.
void AddTorso(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out);
void AddArms(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out);
void AddLegs(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out);
void AddHead(const PersonSpec& person, const Dims& d, const Skeleton& s, PrimitiveList& out);
double OuterThickness(const Appearance& a);

// Props (scene_props.cc), in the world frame. Footprint half extents are along the prop's
// front (x) and side (y) axes.
Eigen::Vector2d PropHalfExtents(const Prop& prop);
PrimitiveList BuildProp(const Prop& prop);

// The floor a planned person may stand on (scene_view.cc): inside the sensor's horizontal field
// of view, inside the room, clear of props.
class FloorView {
 public:
  FloorView(const View& view, const Room& room);
  double LeftBearing() const { return left_; }
  double RightBearing() const { return right_; }
  // Bearing inside the limits with `lateral_margin` metres to spare on both sides.
  bool InView(const Eigen::Vector2d& p, double lateral_margin) const;
  bool Free(const Eigen::Vector2d& p, double clearance) const;
  bool Usable(const Eigen::Vector2d& p, double dmin, double dmax, double margin) const;
  bool SegmentUsable(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double dmin, double dmax,
                     double margin) const;
  // A random usable point, or `fallback` when none is found.
  Eigen::Vector2d Draw(Rng& rng, double dmin, double dmax, double margin,
                       const Eigen::Vector2d& fallback) const;

 private:
  const Room& room_;
  double left_ = 0.6, right_ = -0.6;
};

}  // namespace tessera::synth::internal
