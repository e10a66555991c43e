#include "core/synth/scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::synth {
namespace {

TEST(Scene, FloorTopIsAtZeroAndEverythingIsBackground) {
  Rng rng(7);
  const Room room = DrawRoom(RoomOptions{}, rng);
  const PrimitiveList prims = BuildRoom(room);
  bool floor = false;
  for (const Primitive& p : prims) {
    EXPECT_EQ(p.instance, 0);
    EXPECT_TRUE(p.part == Part::kBackground || p.part == Part::kFurniture ||
                p.part == Part::kDistractor);
    if (p.shape == Shape::kBox && p.part == Part::kBackground && p.radii.z() < 0.05 &&
        std::abs(p.centre.z() + p.radii.z()) < 1e-9 && p.centre.x() - p.radii.x() <= 0.0 &&
        p.centre.x() + p.radii.x() >= room.back_wall_x && p.radii.y() >= room.half_width) {
      floor = true;
    }
  }
  EXPECT_TRUE(floor);
}

TEST(Scene, SameSeedSameRoom) {
  RoomOptions o;
  o.home = true;
  o.distractors = 2;
  Rng a(11), b(11);
  const Room ra = DrawRoom(o, a), rb = DrawRoom(o, b);
  ASSERT_EQ(ra.props.size(), rb.props.size());
  for (size_t i = 0; i < ra.props.size(); ++i) {
    EXPECT_EQ(ra.props[i].position, rb.props[i].position);
    EXPECT_EQ(ra.props[i].variant, rb.props[i].variant);
  }
  const PrimitiveList pa = BuildRoom(ra), pb = BuildRoom(rb);
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].centre, pb[i].centre);
}

TEST(Scene, HomeRoomsHaveSeatsAndFurnitureInsideTheRoom) {
  int with_seats = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    RoomOptions o;
    o.home = true;
    o.distractors = 2;
    const Room room = DrawRoom(o, rng);
    EXPECT_GE(room.props.size(), 3u) << seed;
    if (!RoomSeats(room).empty()) ++with_seats;
    for (const Seat& s : RoomSeats(room)) {
      EXPECT_GT(s.height, 0.3);
      EXPECT_LT(s.height, 0.6);
    }
    for (const Primitive& p : BuildRoom(room)) {
      if (p.part == Part::kBackground) continue;
      EXPECT_LT(p.centre.x(), room.back_wall_x) << seed;
      EXPECT_LT(std::abs(p.centre.y()), room.half_width) << seed;
    }
    // Props do not overlap (a chair may stand close to its table).
    for (size_t i = 0; i < room.props.size(); ++i) {
      for (size_t j = 0; j < room.props.size(); ++j) {
        if (i == j) continue;
        EXPECT_GT(FootprintDistance(room.props[i], room.props[j].position), 0.0);
      }
    }
  }
  EXPECT_GE(with_seats, 18);
}

TEST(Scene, NonHomePropsStayOutOfTheWalkingArea) {
  int props = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    RoomOptions o;
    o.distractors = 3;
    const Room room = DrawRoom(o, rng);
    for (const Prop& p : room.props) {
      ++props;
      const double d = p.position.norm();
      const double bearing = std::abs(std::atan2(p.position.y(), p.position.x()));
      EXPECT_TRUE(d > o.keep_clear_far || bearing > 0.6) << seed << " d " << d << " b " << bearing;
    }
  }
  EXPECT_GT(props, 40);
}

TEST(Scene, DistractorsAreNotPeople) {
  Room room;
  for (const PropKind kind :
       {PropKind::kMannequin, PropKind::kDoll, PropKind::kCoatStand, PropKind::kPlant}) {
    Prop p;
    p.kind = kind;
    p.position = {5.0, 1.0};
    p.scale = kind == PropKind::kDoll ? 0.4 : 1.0;
    room.props.push_back(p);
  }
  double doll_top = 0.0, mannequin_top = 0.0;
  for (const Primitive& p : BuildRoom(room)) {
    EXPECT_EQ(p.instance, 0);
    if (p.part == Part::kBackground) continue;
    EXPECT_EQ(p.part, Part::kDistractor);
    const double top = p.shape == Shape::kRoundCone || p.shape == Shape::kCone
                           ? std::max(p.p0.z(), p.p1.z())
                           : p.centre.z();
    (p.radii.norm() < 0.3 && top < 1.0 ? doll_top : mannequin_top) =
        std::max(p.radii.norm() < 0.3 && top < 1.0 ? doll_top : mannequin_top, top);
  }
  EXPECT_GT(mannequin_top, 1.4);
  EXPECT_GT(doll_top, 0.5);
}

}  // namespace
}  // namespace tessera::synth
