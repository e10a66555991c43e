#include "core/synth/motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace tessera::synth {
namespace {

View LevelView(double height, double pitch_deg = 0.0) {
  View v;
  v.intrinsics = {512, 424, 365.0, 365.0, 255.5, 211.5};
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  v.camera_to_world.topLeftCorner<3, 3>() =
      level *
      Eigen::AngleAxisd(-pitch_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitX()).matrix();
  v.camera_to_world(2, 3) = height;
  return v;
}

// Half the horizontal field of view of the level sensor above.
double HalfFov() { return std::atan2(256.0, 365.0); }

Room TestRoom(uint64_t seed, bool home = false, int distractors = 2) {
  Rng rng(seed);
  RoomOptions o;
  o.home = home;
  o.distractors = distractors;
  return DrawRoom(o, rng);
}

double Bearing(const Eigen::Vector2d& p) { return std::atan2(p.y(), p.x()); }
// Where the SRL authors' positions, which the plans follow, would put a sensor-frame point.
Eigen::Vector2d InAuthorsFrame(const Eigen::Vector2d& p) {
  return p - Eigen::Vector2d(kSrlOriginAhead, 0.0);
}
double AuthorsDistance(const Eigen::Vector2d& p) { return InAuthorsFrame(p).norm(); }
double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

void ExpectInViewAndRoom(const std::vector<BodyPose>& poses, const Room& room) {
  for (const BodyPose& p : poses) {
    EXPECT_LT(std::abs(Bearing(p.position)), HalfFov()) << p.position.transpose();
    EXPECT_LT(p.position.x(), room.back_wall_x - 0.3);
    EXPECT_LT(std::abs(p.position.y()), room.half_width - 0.3);
    for (const Prop& prop : room.props) EXPECT_GT(FootprintDistance(prop, p.position), 0.2);
  }
}

// At the real distances: 2.04-2.63 m from the authors' origin (docs/accuracy.md, All four
// sequences).
TEST(Motion, Sequence1TurnsClockwiseIn45DegreeStepsAt2_5m) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    const Room room = TestRoom(seed);
    const auto poses = PlanSrlSequence(1, SequenceTiming{}, LevelView(1.2), room, rng);
    ASSERT_EQ(poses.size(), 8u);
    for (size_t k = 0; k < poses.size(); ++k) {
      const double d = AuthorsDistance(poses[k].position);
      EXPECT_GE(d, 2.02);
      EXPECT_LE(d, 2.65);
      EXPECT_LT(std::abs(Bearing(poses[k].position)), 0.1);
      EXPECT_EQ(poses[k].stride, 0.0);
      // Each turn re-plants the feet (docs/accuracy.md, Stance).
      EXPECT_LE(std::abs(poses[k].stance_change), 0.03);
      EXPECT_LE(std::abs(poses[k].stagger), 0.06);
      if (k == 0) continue;
      EXPECT_NE(poses[k].stagger, poses[k - 1].stagger);
      EXPECT_NEAR(Wrap(poses[k].heading_rad - poses[k - 1].heading_rad), -std::numbers::pi / 4.0,
                  0.02);
    }
  }
}

// From 0.53-0.84 m to 3.49-3.98 m from the authors' origin, as their positions of sequence 3
// (docs/accuracy.md, Walking distances), at a constant speed, heading along the path, the sides at
// the view's edges (in a room without props, which narrow it).
TEST(Motion, Sequence3WalksALoopFromNearToFar) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    SequenceTiming t{300, 1.0 / 15.0};
    const auto poses = PlanSrlSequence(3, t, LevelView(1.2), TestRoom(seed, false, 0), rng);
    ASSERT_EQ(poses.size(), 300u);
    double nearest = 10.0, farthest = 0.0, widest = 0.0;
    std::vector<double> speeds, near_speeds;
    for (size_t k = 0; k < poses.size(); ++k) {
      const double d = AuthorsDistance(poses[k].position);
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
      widest = std::max(widest, std::abs(Bearing(poses[k].position)));
      EXPECT_LE(poses[k].stride, 1.0);
      EXPECT_EQ(poses[k].stride == 1.0, d >= 1.4);
      if (k == 0) continue;
      const Eigen::Vector2d step = poses[k].position - poses[k - 1].position;
      const double before = AuthorsDistance(poses[k - 1].position);
      if (d > 1.45 && before > 1.45) speeds.push_back(step.norm() / t.interval_s);
      if (d < 0.8 && before < 0.8) near_speeds.push_back(step.norm() / t.interval_s);
      const Eigen::Vector2d heading(std::cos(poses[k].heading_rad), std::sin(poses[k].heading_rad));
      EXPECT_GT(heading.dot(step.normalized()), 0.99) << seed << " frame " << k;
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    EXPECT_GE(nearest, 0.52);
    EXPECT_LE(nearest, 0.86);
    EXPECT_GE(farthest, 3.45);
    EXPECT_LE(farthest, 4.0);
    EXPECT_GT(widest, HalfFov() - 0.12);
    // Walking speed away from the sensor, at most 0.6 of it nearer than 0.8 m (the real walks'
    // speeds, docs/accuracy.md, Walking speeds).
    const auto [slowest, fastest] = std::minmax_element(speeds.begin(), speeds.end());
    EXPECT_GT(*slowest, 0.85);
    EXPECT_LT(*fastest, 1.21);
    for (const double v : near_speeds) {
      EXPECT_LT(v, 0.61 * *fastest);
      EXPECT_GT(v, 0.44 * *slowest);
    }
  }
}

// As the SRL authors' close-ups (docs/accuracy.md, Sequence 4's walk): in from 2.3-3.3 m, at arm's
// length (0.55-1.0 m), out once to beyond 1.7 m with the back to the sensor, and in again; most
// recordings end at arm's length facing the sensor. 43% of the real frames lie nearer than 1.0 m.
TEST(Motion, Sequence4WalksInInteractsStepsOutAndComesBack) {
  int frames = 0, close = 0, end_facing = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    SequenceTiming t{200, 1.0 / 15.0};
    const auto poses = PlanSrlSequence(4, t, LevelView(1.0), TestRoom(seed), rng);
    ASSERT_EQ(poses.size(), 200u);
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    EXPECT_GE(poses[0].position.norm(), 2.25);
    EXPECT_LE(poses[0].position.norm(), 3.35);
    EXPECT_LT(poses.back().position.norm(), 1.1);
    int outings = 0, back_turned = 0;
    bool was_near = false;
    for (const BodyPose& pose : poses) {
      const double d = pose.position.norm();
      EXPECT_GE(d, 0.5);
      const double facing = std::atan2(-pose.position.y(), -pose.position.x());
      const double off = std::abs(Wrap(pose.heading_rad - facing));
      if (d < 1.05) was_near = true;
      if (d > 1.7 && was_near) ++outings, was_near = false;
      back_turned += d > 1.2 && off > 2.6;
      close += d < 1.0;
      ++frames;
    }
    EXPECT_EQ(outings, 1);
    EXPECT_GT(back_turned, 5);
    const BodyPose& last = poses.back();
    const double facing = std::atan2(-last.position.y(), -last.position.x());
    end_facing += last.position.norm() < 1.05 && std::abs(Wrap(last.heading_rad - facing)) < 0.3;
  }
  EXPECT_GE(end_facing, 4);
  EXPECT_GT(close, 0.3 * frames);
  EXPECT_LT(close, 0.6 * frames);
}

TEST(Motion, AllSequencesStayInTheFieldOfViewAndTheRoom) {
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    for (int seq = 1; seq <= 4; ++seq) {
      for (const double pitch : {0.0, 12.0}) {
        Rng rng(seed * 10 + static_cast<uint64_t>(seq));
        const Room room = TestRoom(seed);
        SequenceTiming t{seq == 1 ? 8 : 150, 1.0 / 15.0};
        SCOPED_TRACE(testing::Message() << "seed " << seed << " seq " << seq << " pitch " << pitch);
        ExpectInViewAndRoom(PlanSrlSequence(seq, t, LevelView(1.2, pitch), room, rng), room);
      }
    }
  }
}

TEST(Motion, Sequence2WalksAtWalkingSpeedWithGaitFollowingDistance) {
  Rng rng(5);
  SequenceTiming t{300, 1.0 / 15.0};
  const auto poses = PlanSrlSequence(2, t, LevelView(1.2), TestRoom(5), rng);
  double path = 0.0, max_speed = 0.0;
  for (size_t k = 1; k < poses.size(); ++k) {
    const double step = (poses[k].position - poses[k - 1].position).norm();
    path += step;
    max_speed = std::max(max_speed, step / t.interval_s);
    const double dphase =
        std::remainder(poses[k].gait_phase - poses[k - 1].gait_phase, 2.0 * std::numbers::pi);
    EXPECT_NEAR(dphase, step * std::numbers::pi / 0.7, 1e-6);
    EXPECT_GE(poses[k].position.norm(), 0.58);
    EXPECT_LE(poses[k].position.norm(), 4.52);
  }
  EXPECT_LT(max_speed, 1.45);
  EXPECT_GT(path / (t.frames * t.interval_s), 0.5);
}

// The path all the real subjects of sequence 2 walked (docs/accuracy.md, The walking pattern of
// sequence 2), in 450 frames at 15 Hz (the real recordings' upper quartile is 406): out from in
// front of the sensor to the far centre, back to the nearest point, to the far left, along the back
// to the far right, to the middle left and the middle right, in that order, in a room without
// props (one at the view's edge may pull a turn inwards); 8.7% of the real frames lie nearer than
// 0.8 m. Positions and distances in the authors' frame, as the real ones.
TEST(Motion, Sequence2WalksTheRealPath) {
  int frames = 0, near = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    SequenceTiming t{450, 1.0 / 15.0};
    const auto poses = PlanSrlSequence(2, t, LevelView(1.2), TestRoom(seed, false, 0), rng);
    const auto deg = [](const Eigen::Vector2d& p) { return Bearing(p) * 180.0 / std::numbers::pi; };
    const std::vector<std::pair<const char*, std::function<bool(const Eigen::Vector2d&)>>> turns = {
        {"far centre", [&](const auto& p) { return p.norm() > 3.3 && std::abs(deg(p)) < 10.0; }},
        {"nearest", [&](const auto& p) { return p.norm() < 0.8; }},
        {"far left", [&](const auto& p) { return p.norm() > 2.8 && deg(p) > 15.0; }},
        {"far right", [&](const auto& p) { return p.norm() > 2.8 && deg(p) < -15.0; }},
        {"middle left", [&](const auto& p) { return p.norm() < 2.3 && deg(p) > 8.0; }},
        {"middle right", [&](const auto& p) { return p.norm() < 2.3 && deg(p) < -8.0; }},
    };
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    EXPECT_LT(AuthorsDistance(poses[0].position), 0.8);
    EXPECT_LT(std::abs(deg(InAuthorsFrame(poses[0].position))), 25.0);
    size_t reached = 0;
    for (const BodyPose& pose : poses) {
      const Eigen::Vector2d q = InAuthorsFrame(pose.position);
      if (reached < turns.size() && turns[reached].second(q)) ++reached;
      near += q.norm() < 0.8;
      ++frames;
    }
    EXPECT_EQ(reached, turns.size())
        << "missed " << turns[std::min(reached, turns.size() - 1)].first;
  }
  EXPECT_GT(near, 0.05 * frames);
  EXPECT_LT(near, 0.13 * frames);
}

// The real walkers of sequence 2 walk at about half their speed nearer than 0.8 m to the
// authors' origin.
TEST(Motion, Sequence2SlowsDownNearTheSensor) {
  double near = 0.0, far = 0.0;
  int near_steps = 0, far_steps = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Rng rng(seed);
    SequenceTiming t{600, 1.0 / 15.0};
    const auto poses = PlanSrlSequence(2, t, LevelView(1.2), TestRoom(seed), rng);
    for (size_t k = 1; k < poses.size(); ++k) {
      const double v = (poses[k].position - poses[k - 1].position).norm() / t.interval_s;
      const double a = AuthorsDistance(poses[k].position);
      const double b = AuthorsDistance(poses[k - 1].position);
      const double d = std::max(a, b), d0 = std::min(a, b);
      if (v < 0.3) continue;  // turning on the spot or pausing
      if (d < 0.8) near += v, ++near_steps;
      if (d0 > 1.5) far += v, ++far_steps;
    }
  }
  ASSERT_GT(near_steps, 20);
  ASSERT_GT(far_steps, 200);
  EXPECT_LT((near / near_steps) / (far / far_steps), 0.65);
}

TEST(Motion, SameSeedSamePoses) {
  for (int seq = 1; seq <= 4; ++seq) {
    Rng a(42), b(42);
    const Room room = TestRoom(9);
    SequenceTiming t{60, 1.0 / 15.0};
    const auto pa = PlanSrlSequence(seq, t, LevelView(1.2), room, a);
    const auto pb = PlanSrlSequence(seq, t, LevelView(1.2), room, b);
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t k = 0; k < pa.size(); ++k) {
      EXPECT_EQ(pa[k].position, pb[k].position);
      EXPECT_EQ(pa[k].heading_rad, pb[k].heading_rad);
      EXPECT_EQ(pa[k].gait_phase, pb[k].gait_phase);
    }
  }
}

TEST(Motion, UnknownSequenceIsRefused) {
  Rng rng(1);
  EXPECT_THROW(PlanSrlSequence(5, SequenceTiming{}, LevelView(1.2), TestRoom(1), rng),
               std::invalid_argument);
}

TEST(Motion, HomeScenePeopleKeepApartSitAndGesture) {
  int sat = 0, gestured = 0, bent = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    const Room room = TestRoom(seed, true);
    SequenceTiming t{450, 1.0 / 15.0};
    const auto plan = PlanHomeScene(3, t, LevelView(1.4, 8.0), room, rng);
    ASSERT_EQ(plan.size(), 3u);
    for (const auto& person : plan) ASSERT_EQ(person.size(), 450u);
    for (size_t k = 0; k < 450; ++k) {
      for (size_t i = 0; i < 3; ++i) {
        const BodyPose& p = plan[i][k];
        sat += p.sit >= 1.0;
        gestured += p.gesture != Gesture::kNone;
        bent += p.bend > 0.5;
        EXPECT_LT(p.position.x(), room.back_wall_x);
        EXPECT_LT(std::abs(p.position.y()), room.half_width);
        if (p.sit == 0.0) {
          for (const Prop& prop : room.props) EXPECT_GT(FootprintDistance(prop, p.position), -0.01);
        }
        for (size_t j = i + 1; j < 3; ++j) {
          EXPECT_GT((p.position - plan[j][k].position).norm(), 0.4)
              << "seed " << seed << " frame " << k;
        }
      }
    }
  }
  EXPECT_GT(sat, 0);
  EXPECT_GT(gestured, 0);
  EXPECT_GT(bent, 0);
}

}  // namespace
}  // namespace tessera::synth
