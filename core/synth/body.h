#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/synth/person.h"
#include "core/synth/primitives.h"

namespace tessera::synth {

enum class Gesture { kNone, kRaiseHand, kPoint, kWave };

// The pose of a person in one frame, world frame. A person stands upright at `position` facing
// `heading_rad` (world yaw of the chest's forward direction, 0 = +x, counter-clockwise).
struct BodyPose {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world x/y of the point between the feet
  double heading_rad = 0.0;
  double gait_phase = 0.0;  // radians; one stride cycle is 2 pi
  double stride = 0.0;      // 0 standing .. 1 normal walk (scales leg and arm swing)
  // Standing, the feet are placed as the person's Stance puts them, changed by these: wider by
  // `stance_change` and the left foot ahead of the right by `stagger` (metres; re-planted feet).
  double stance_change = 0.0;
  double stagger = 0.0;
  double sit = 0.0;  // 0 standing .. 1 seated (hips at `seat_height`)
  double seat_height = 0.45;
  double bend = 0.0;  // forward torso pitch, radians (picking something up)
  Gesture gesture = Gesture::kNone;
  bool gesture_right = true;   // which hand gestures
  double gesture_phase = 0.0;  // radians, for waving
};

struct BodyHand {
  std::string side;  // "left" or "right"
  Eigen::Vector3d world;
};

// A posed, dressed person as primitives, with the landmarks the ground truth needs.
struct BodyModel {
  PrimitiveList primitives;     // all carry `instance`
  Eigen::Vector3d head_top;     // highest point of the head (hair and hat included)
  Eigen::Vector3d centroid;     // volume-weighted centre of the body
  std::vector<BodyHand> hands;  // left then right
};

// Builds the articulated body (head, neck, torso, upper arms, forearms, hands, thighs, shins, feet)
// with hair, clothes and accessories of `person` in `pose`. `instance` is written into every
// primitive.
BodyModel BuildBody(const PersonSpec& person, const BodyPose& pose, uint16_t instance);

}  // namespace tessera::synth
