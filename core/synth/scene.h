#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/synth/primitives.h"
#include "core/types/ground_truth.h"
#include "core/util/random.h"

namespace tessera::synth {

enum class PropKind {
  kChair,
  kTable,
  kSofa,
  kShelf,
  kCabinet,
  kCoatStand,  // pole with a hanging coat: person-sized, not a person
  kPlant,      // tall plant in a pot
  kMannequin,  // a body at full scale, instance 0
  kDoll,       // a body at small scale (~0.6-0.9 m), instance 0
};

struct Prop {
  PropKind kind = PropKind::kChair;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // world x/y of the footprint centre
  double yaw_rad = 0.0;
  double scale = 1.0;
  uint64_t variant = 0;  // drawn by DrawRoom: picks the prop's colours and details
};

// A room seen by a sensor at the world origin: floor at z = 0, walls behind and beside the
// walking area, furniture and distractors.
struct Room {
  double back_wall_x = 6.0;  // world x of the wall facing the sensor
  double half_width = 3.5;   // side walls at y = +-half_width
  Material floor;
  Material walls;
  std::vector<Prop> props;
};

struct RoomOptions {
  bool home = false;    // CAD-60-like living room / kitchen: furniture to sit at and stand by
  int distractors = 1;  // person-sized props (coat stand, plant, shelf, mannequin, doll)
  double keep_clear_near = 0.5;  // props stay out of the walking area between these distances
  double keep_clear_far = 4.5;   // from the sensor (unless `home`)
};

Room DrawRoom(const RoomOptions& options, Rng& rng);

// Floor, walls and props as primitives (instance 0).
PrimitiveList BuildRoom(const Room& room);

// A place to sit: where the hips go (BodyPose::position with sit = 1), the direction a seated
// person faces (BodyPose::heading_rad) and the height of the seat's top (BodyPose::seat_height).
struct Seat {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double height = 0.45;
};

// The seats of the room's chairs (one each) and sofas (two or three each).
std::vector<Seat> RoomSeats(const Room& room);

// Signed horizontal distance from `point` to the prop's footprint (negative inside), for keeping
// walkers out of furniture.
double FootprintDistance(const Prop& prop, const Eigen::Vector2d& point);

// The room's props as the ground truth lists them (recording.json's `objects`): kind name,
// footprint, and the height of their highest point.
std::vector<SceneObject> SceneObjectsOf(const Room& room);
const char* PropKindName(PropKind kind);

}  // namespace tessera::synth
