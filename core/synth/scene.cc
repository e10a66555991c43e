#include "core/synth/scene.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/synth/body_internal.h"

namespace tessera::synth {
namespace {

using internal::kPi;

constexpr double kWallHeight = 2.6;
constexpr double kPropClearance = 0.3;  // between props: room for a person to pass

Material Surface(double r, double g, double b, double texture) {
  Material m;
  m.albedo = {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
  m.ir_reflectance = static_cast<float>(std::clamp(0.1 + 0.6 * (r + g + b) / 3.0, 0.08, 0.8));
  m.texture = static_cast<float>(texture);
  return m;
}

// Indoor floors, a third of them dark: dark floors are where depth and colour segmentation of
// dark trousers and shoes get hard.
Material DrawFloor(Rng& rng) {
  static constexpr std::array<std::array<double, 4>, 9> kFloors{{
      {0.62, 0.46, 0.3, 0.35},   // oak
      {0.3, 0.19, 0.11, 0.35},   // walnut
      {0.45, 0.45, 0.46, 0.5},   // grey carpet
      {0.62, 0.56, 0.46, 0.5},   // beige carpet
      {0.8, 0.78, 0.74, 0.25},   // light tiles
      {0.2, 0.2, 0.21, 0.25},    // dark tiles
      {0.55, 0.55, 0.53, 0.15},  // concrete
      {0.72, 0.6, 0.45, 0.3},    // laminate
      {0.16, 0.2, 0.28, 0.45},   // dark blue carpet
  }};
  const auto& f = kFloors[static_cast<size_t>(rng.Index(static_cast<int>(kFloors.size())))];
  const double jitter = rng.Uniform(0.85, 1.12);
  Material m = Surface(f[0] * jitter, f[1] * jitter, f[2] * jitter, f[3]);
  m.specular = static_cast<float>(rng.Uniform(0.0, 0.25));
  return m;
}

Material DrawWalls(Rng& rng) {
  static constexpr std::array<std::array<double, 3>, 7> kWalls{{{0.92, 0.91, 0.88},
                                                                {0.86, 0.82, 0.72},
                                                                {0.78, 0.79, 0.8},
                                                                {0.72, 0.8, 0.84},
                                                                {0.78, 0.84, 0.74},
                                                                {0.9, 0.85, 0.8},
                                                                {0.6, 0.6, 0.62}}};
  const auto& w = kWalls[static_cast<size_t>(rng.Index(static_cast<int>(kWalls.size())))];
  const double jitter = rng.Uniform(0.9, 1.05);
  return Surface(w[0] * jitter, w[1] * jitter, w[2] * jitter, rng.Uniform(0.0, 0.12));
}

Prop MakeProp(PropKind kind) {
  Prop p;
  p.kind = kind;
  return p;
}

Eigen::Matrix2d Rot2(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// Corners and edge midpoints: enough samples to tell rectangles of furniture size apart.
std::vector<Eigen::Vector2d> Outline(const Prop& p) {
  const Eigen::Vector2d h = internal::PropHalfExtents(p);
  std::vector<Eigen::Vector2d> pts;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j)
      pts.push_back(p.position + Rot2(p.yaw_rad) * Eigen::Vector2d(i * h.x(), j * h.y()));
  }
  return pts;
}

bool Fits(const Room& room, const Prop& p, double clearance) {
  for (const Eigen::Vector2d& q : Outline(p)) {
    if (q.x() > room.back_wall_x - 0.02 || std::abs(q.y()) > room.half_width - 0.02 ||
        q.x() < 0.4) {
      return false;
    }
  }
  for (const Prop& other : room.props) {
    for (const Eigen::Vector2d& q : Outline(p)) {
      if (FootprintDistance(other, q) < clearance) return false;
    }
    for (const Eigen::Vector2d& q : Outline(other)) {
      if (FootprintDistance(p, q) < clearance) return false;
    }
  }
  return true;
}

// Up to 40 draws of `place`; keeps the first that fits.
template <typename Place>
bool TryPlace(Room& room, Rng& rng, Prop prop, double clearance, Place place) {
  for (int attempt = 0; attempt < 40; ++attempt) {
    place(rng, prop);
    if (Fits(room, prop, clearance)) {
      prop.variant = rng.Next();
      room.props.push_back(prop);
      return true;
    }
  }
  return false;
}

// Against a wall, its back to it, facing into the room.
void AgainstWall(const Room& room, Rng& rng, Prop& p) {
  const Eigen::Vector2d h = internal::PropHalfExtents(p);
  const int wall = rng.Index(3);  // 0 back, 1 left, 2 right
  if (wall == 0) {
    p.yaw_rad = kPi;
    p.position = {room.back_wall_x - h.x() - 0.03,
                  rng.Uniform(-room.half_width + h.y() + 0.1, room.half_width - h.y() - 0.1)};
    return;
  }
  const double side = wall == 1 ? 1.0 : -1.0;
  p.yaw_rad = -side * 0.5 * kPi;
  p.position = {rng.Uniform(1.8, room.back_wall_x - h.y() - 0.1),
                side * (room.half_width - h.x() - 0.03)};
}

void PlaceHomeFurniture(Room& room, Rng& rng) {
  const Prop sofa = MakeProp(PropKind::kSofa);
  TryPlace(room, rng, sofa, kPropClearance, [&](Rng& r, Prop& p) { AgainstWall(room, r, p); });
  const Prop table = MakeProp(PropKind::kTable);
  const bool placed = TryPlace(room, rng, table, 0.6, [&](Rng& r, Prop& p) {
    p.position = {r.Uniform(2.0, std::max(2.1, room.back_wall_x - 1.6)),
                  r.Uniform(-room.half_width + 1.0, room.half_width - 1.0)};
    p.yaw_rad = r.Bernoulli(0.5) ? 0.0 : 0.5 * kPi;
  });
  if (placed) {
    const Prop t = room.props.back();
    const int chairs = 2 + rng.Index(2);
    for (int i = 0; i < chairs; ++i) {
      const Prop chair = MakeProp(PropKind::kChair);
      TryPlace(room, rng, chair, 0.05, [&](Rng& r, Prop& p) {
        // At one of the table's long sides or ends, facing it.
        const int slot = r.Index(4);
        const Eigen::Vector2d h = internal::PropHalfExtents(t);
        const Eigen::Vector2d local =
            slot < 2 ? Eigen::Vector2d((slot == 0 ? 1 : -1) * (h.x() + 0.2), r.Uniform(-0.3, 0.3))
                     : Eigen::Vector2d(r.Uniform(-0.1, 0.1), (slot == 2 ? 1 : -1) * (h.y() + 0.2));
        p.position = t.position + Rot2(t.yaw_rad) * local;
        const Eigen::Vector2d to_table = t.position - p.position;
        p.yaw_rad = std::atan2(to_table.y(), to_table.x());
      });
    }
  }
  for (const PropKind kind : {PropKind::kShelf, PropKind::kCabinet, PropKind::kCabinet}) {
    if (kind == PropKind::kCabinet && rng.Bernoulli(0.35)) continue;
    TryPlace(room, rng, MakeProp(kind), kPropClearance,
             [&](Rng& r, Prop& p) { AgainstWall(room, r, p); });
  }
}

PropKind DrawDistractorKind(Rng& rng) {
  static constexpr std::array<PropKind, 5> kKinds{PropKind::kCoatStand, PropKind::kPlant,
                                                  PropKind::kShelf, PropKind::kMannequin,
                                                  PropKind::kDoll};
  return kKinds[static_cast<size_t>(rng.Index(static_cast<int>(kKinds.size())))];
}

double DrawScale(PropKind kind, Rng& rng) {
  switch (kind) {
    case PropKind::kDoll:
      return rng.Uniform(0.35, 0.5);
    case PropKind::kMannequin:
      return rng.Uniform(0.95, 1.05);
    case PropKind::kPlant:
      return rng.Uniform(0.85, 1.15);
    default:
      return 1.0;
  }
}

// Outside the walking area (beyond keep_clear_far, or at the edge of the view at walking
// distances), facing roughly towards the sensor.
void PlaceOutsideWalkingArea(const Room& room, const RoomOptions& o, Rng& rng, Prop& p) {
  double bearing, distance;
  if (rng.Bernoulli(0.7) && room.back_wall_x > o.keep_clear_far + 0.6) {
    distance = rng.Uniform(o.keep_clear_far + 0.3, room.back_wall_x - 0.3);
    bearing = rng.Uniform(-0.5, 0.5);
  } else {
    distance = rng.Uniform(std::max(1.5, o.keep_clear_near), o.keep_clear_far);
    const double side = rng.Bernoulli(0.5) ? 1.0 : -1.0;
    bearing = side * rng.Uniform(0.68, 0.85);
  }
  p.position = distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  p.yaw_rad = std::atan2(-p.position.y(), -p.position.x()) + rng.Uniform(-0.6, 0.6);
}

}  // namespace

double FootprintDistance(const Prop& prop, const Eigen::Vector2d& point) {
  const Eigen::Vector2d h = internal::PropHalfExtents(prop);
  const Eigen::Vector2d local = Rot2(prop.yaw_rad).transpose() * (point - prop.position);
  const Eigen::Vector2d q = local.cwiseAbs() - h;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

Room DrawRoom(const RoomOptions& options, Rng& rng) {
  Room room;
  if (options.home) {
    room.back_wall_x = rng.Uniform(4.3, 6.0);
    room.half_width = rng.Uniform(2.2, 3.3);
  } else {
    room.back_wall_x = rng.Uniform(options.keep_clear_far + 0.8, options.keep_clear_far + 2.6);
    room.half_width = rng.Uniform(2.4, 4.0);
  }
  room.floor = DrawFloor(rng);
  room.walls = DrawWalls(rng);
  if (options.home) PlaceHomeFurniture(room, rng);
  for (int i = 0; i < options.distractors; ++i) {
    Prop p = MakeProp(DrawDistractorKind(rng));
    p.scale = DrawScale(p.kind, rng);
    TryPlace(room, rng, p, kPropClearance, [&](Rng& r, Prop& q) {
      if (options.home) {
        AgainstWall(room, r, q);
      } else {
        PlaceOutsideWalkingArea(room, options, r, q);
      }
    });
  }
  return room;
}

PrimitiveList BuildRoom(const Room& room) {
  using internal::MakeBox;
  PrimitiveList out;
  const Eigen::Matrix3d id = Eigen::Matrix3d::Identity();
  const double near_x = -0.5;
  const double length = room.back_wall_x - near_x;
  const double mid_x = 0.5 * (room.back_wall_x + near_x);
  out.push_back(MakeBox({mid_x, 0.0, -0.01}, {0.5 * length, room.half_width, 0.01}, id, room.floor,
                        Part::kBackground));
  out.push_back(MakeBox({room.back_wall_x + 0.05, 0.0, 0.5 * kWallHeight},
                        {0.05, room.half_width + 0.1, 0.5 * kWallHeight}, id, room.walls,
                        Part::kBackground));
  for (const double side : {1.0, -1.0}) {
    out.push_back(MakeBox({mid_x, side * (room.half_width + 0.05), 0.5 * kWallHeight},
                          {0.5 * length, 0.05, 0.5 * kWallHeight}, id, room.walls,
                          Part::kBackground));
  }
  // A ceiling: sensors pitched up, and people standing near, see it.
  out.push_back(MakeBox({mid_x, 0.0, kWallHeight + 0.02}, {0.5 * length, room.half_width, 0.02}, id,
                        internal::Tinted(room.walls, 1.1), Part::kBackground));
  // Skirting boards: a horizontal edge at the floor that floor fits and segmentation must cope
  // with.
  Material skirting = internal::Tinted(room.walls, 0.8);
  out.push_back(MakeBox({room.back_wall_x - 0.006, 0.0, 0.04}, {0.006, room.half_width, 0.04}, id,
                        skirting, Part::kBackground));
  for (const double side : {1.0, -1.0}) {
    out.push_back(MakeBox({mid_x, side * (room.half_width - 0.006), 0.04},
                          {0.5 * length, 0.006, 0.04}, id, skirting, Part::kBackground));
  }
  for (const Prop& p : room.props) {
    const PrimitiveList prims = internal::BuildProp(p);
    out.insert(out.end(), prims.begin(), prims.end());
  }
  for (Primitive& p : out) p.instance = 0;
  return out;
}

namespace {

// The highest point of a primitive (the extent of the rotated shape along z; for a cone the rim
// of its higher cap disc).
double TopOf(const Primitive& p) {
  switch (p.shape) {
    case Shape::kBox:
      return p.centre.z() + p.rotation.row(2).cwiseAbs().dot(p.radii);
    case Shape::kEllipsoid:
      return p.centre.z() + p.rotation.row(2).cwiseProduct(p.radii.transpose()).norm();
    case Shape::kRoundCone:
      return std::max(p.p0.z() + p.r0, p.p1.z() + p.r1);
    case Shape::kCone: {
      const Eigen::Vector3d axis = (p.p1 - p.p0).normalized();
      const double tilt = std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z()));
      return std::max(p.p0.z() + p.r0 * tilt, p.p1.z() + p.r1 * tilt);
    }
  }
  return 0.0;
}

}  // namespace

const char* PropKindName(PropKind kind) {
  switch (kind) {
    case PropKind::kChair:
      return "chair";
    case PropKind::kTable:
      return "table";
    case PropKind::kSofa:
      return "sofa";
    case PropKind::kShelf:
      return "shelf";
    case PropKind::kCabinet:
      return "cabinet";
    case PropKind::kCoatStand:
      return "coat_stand";
    case PropKind::kPlant:
      return "plant";
    case PropKind::kMannequin:
      return "mannequin";
    case PropKind::kDoll:
      return "doll";
  }
  return "unknown";
}

std::vector<SceneObject> SceneObjectsOf(const Room& room) {
  std::vector<SceneObject> out;
  for (const Prop& p : room.props) {
    SceneObject o;
    o.kind = PropKindName(p.kind);
    o.position = p.position;
    o.half_extent = internal::PropHalfExtents(p);
    o.yaw_deg = p.yaw_rad * 180.0 / kPi;
    for (const Primitive& primitive : internal::BuildProp(p))
      o.height = std::max(o.height, TopOf(primitive));
    out.push_back(o);
  }
  return out;
}

std::vector<Seat> RoomSeats(const Room& room) {
  std::vector<Seat> seats;
  for (const Prop& p : room.props) {
    const Eigen::Matrix2d r = Rot2(p.yaw_rad);
    if (p.kind == PropKind::kChair) {
      seats.push_back({p.position, p.yaw_rad, 0.46 * p.scale});
    } else if (p.kind == PropKind::kSofa) {
      for (const double y : {-0.45, 0.45}) {
        seats.push_back(
            {p.position + r * Eigen::Vector2d(0.06, y) * p.scale, p.yaw_rad, 0.46 * p.scale});
      }
    }
  }
  return seats;
}

}  // namespace tessera::synth
