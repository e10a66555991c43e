// PlanHomeScene (motion.h): several people going about a CAD-60-like room. Each person runs a
// little script (walk somewhere, then sit, stand by a tall prop and gesture, or bend down), all
// stepped together so that they wait for each other instead of walking through each other.

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/synth/body_internal.h"
#include "core/synth/motion.h"

namespace tessera::synth {
namespace {

using internal::Deg;
using internal::Dir;
using internal::FloorView;
using internal::kDt;
using internal::kPi;
using internal::WrapAngle;
using V2 = Eigen::Vector2d;

constexpr double kSeparation = 0.6;  // between people's floor positions (and seated knees)
constexpr double kTransition = 1.0;  // seconds to sit down, stand up, bend

enum class Activity { kWalk, kSit, kStandBy, kBend };

struct Agent {
  BodyPose pose;
  Activity activity = Activity::kWalk;
  std::vector<V2> path;  // remaining waypoints of the current walk
  double timer = 0.0;    // time left in the current stationary activity
  double blocked = 0.0;  // time spent waiting for someone to get out of the way
  std::optional<Seat> seat;
  V2 approach = V2::Zero();  // where a sitter stands before sitting down
  double face = 0.0;         // heading to turn to at the destination
  double speed = 1.1;
  Gesture gesture = Gesture::kNone;

  // Floor points the body covers: the seated also cover the floor under their knees.
  std::vector<V2> Footprint() const {
    std::vector<V2> pts{pose.position};
    if (pose.sit > 0.3) pts.push_back(pose.position + 0.45 * pose.sit * Dir(pose.heading_rad));
    return pts;
  }
};

class HomePlanner {
 public:
  HomePlanner(int persons, const SequenceTiming& t, const View& view, const Room& room, Rng& rng)
      : timing_(t), fv_(view, room), room_(room), rng_(rng), seats_(RoomSeats(room)) {
    for (int i = 0; i < persons; ++i) agents_.push_back(Spawn());
    for (Agent& a : agents_) Choose(a);
  }

  std::vector<std::vector<BodyPose>> Run() {
    std::vector<std::vector<BodyPose>> out(agents_.size());
    double next_frame = 0.0;
    for (double time = 0.0; static_cast<int>(out.front().size()) < timing_.frames; time += kDt) {
      while (static_cast<int>(out.front().size()) < timing_.frames && next_frame <= time + 1e-9) {
        for (size_t i = 0; i < agents_.size(); ++i) out[i].push_back(agents_[i].pose);
        next_frame += timing_.interval_s;
      }
      for (size_t i = 0; i < agents_.size(); ++i) Step(i);
    }
    return out;
  }

 private:
  bool Clear(const V2& p, size_t self, double sep = kSeparation) const {
    for (size_t j = 0; j < agents_.size(); ++j) {
      if (j == self) continue;
      for (const V2& q : agents_[j].Footprint()) {
        if ((p - q).norm() < sep) return false;
      }
    }
    return true;
  }

  V2 DrawSpot(size_t self) {
    for (int i = 0; i < 100; ++i) {
      const V2 p = fv_.Draw(rng_, 1.0, std::min(4.5, room_.back_wall_x - 0.5), 0.3, V2(2.5, 0));
      if (Clear(p, self, 1.0)) return p;
    }
    return fv_.Draw(rng_, 1.0, 4.5, 0.3, V2(2.5, 0.0));
  }

  Agent Spawn() {
    Agent a;
    a.pose.position = DrawSpot(agents_.size());
    a.pose.heading_rad = rng_.Uniform(-kPi, kPi);
    a.speed = rng_.Uniform(0.9, 1.3);
    a.pose.gait_phase = rng_.Uniform(0.0, 2.0 * kPi);
    a.pose.gesture_right = rng_.Bernoulli(0.85);
    return a;
  }

  // Near the goal (a chair's front) only the inside of furniture is off limits.
  bool PathClear(const V2& a, const V2& b, const V2& goal) const {
    const int n = 2 + static_cast<int>((b - a).norm() / 0.1);
    for (int i = 1; i <= n; ++i) {
      const V2 p = a + (b - a) * (static_cast<double>(i) / n);
      if (!fv_.Free(p, (p - goal).norm() < 0.5 ? 0.0 : 0.25)) return false;
    }
    return true;
  }

  // Moving closer than kSeparation to someone is refused; moving away always allowed.
  bool MoveAllowed(const V2& from, const V2& to, size_t self) const {
    for (size_t j = 0; j < agents_.size(); ++j) {
      if (j == self) continue;
      for (const V2& q : agents_[j].Footprint()) {
        if ((to - q).norm() < kSeparation && (to - q).norm() < (from - q).norm()) return false;
      }
    }
    return true;
  }

  // A straight walk, or one via point around furniture; empty when neither is found.
  std::vector<V2> Route(const V2& from, const V2& to) {
    if (PathClear(from, to, to)) return {to};
    for (int i = 0; i < 40; ++i) {
      const V2 via = fv_.Draw(rng_, 0.8, 4.5, 0.0, from);
      if (PathClear(from, via, to) && PathClear(via, to, to)) return {via, to};
    }
    return {};
  }

  std::optional<Seat> FreeSeat(size_t self) {
    std::vector<Seat> free;
    for (const Seat& s : seats_) {
      bool taken = false;
      for (size_t j = 0; j < agents_.size(); ++j) {
        if (j != self && agents_[j].seat && (agents_[j].seat->position - s.position).norm() < 0.5)
          taken = true;
      }
      if (!taken && fv_.InView(s.position, 0.0)) free.push_back(s);
    }
    if (free.empty()) return std::nullopt;
    return free[static_cast<size_t>(rng_.Index(static_cast<int>(free.size())))];
  }

  // Beside a tall prop (coat stand, plant, shelf, mannequin), on its free side.
  std::optional<V2> SpotByTallProp() {
    for (int i = 0; i < 20; ++i) {
      if (room_.props.empty()) break;
      const Prop& p =
          room_.props[static_cast<size_t>(rng_.Index(static_cast<int>(room_.props.size())))];
      if (p.kind == PropKind::kChair || p.kind == PropKind::kTable || p.kind == PropKind::kSofa)
        continue;
      const double r = internal::PropHalfExtents(p).norm() + 0.35;
      const V2 c = p.position + r * Dir(rng_.Uniform(-kPi, kPi));
      if (fv_.Free(c, 0.35) && fv_.InView(c, 0.2) && c.norm() > 1.0) return c;
    }
    return std::nullopt;
  }

  size_t Self(const Agent& a) const { return static_cast<size_t>(&a - agents_.data()); }

  void Choose(Agent& a) {
    const size_t self = Self(a);
    a.seat.reset();
    a.gesture = Gesture::kNone;
    const double roll = rng_.Uniform();
    V2 goal;
    if (roll < 0.35 && (a.seat = FreeSeat(self))) {
      a.activity = Activity::kSit;
      a.approach = a.seat->position + 0.4 * Dir(a.seat->yaw_rad);
      a.face = a.seat->yaw_rad;
      goal = a.approach;
      a.timer = rng_.Uniform(3.0, 8.0);
    } else if (const auto spot = roll < 0.65 ? SpotByTallProp() : std::nullopt) {
      a.activity = Activity::kStandBy;
      goal = *spot;
      a.face = std::atan2(-goal.y(), -goal.x()) + rng_.Uniform(-0.8, 0.8);
      a.timer = rng_.Uniform(2.0, 5.0);
    } else {
      a.activity = roll < 0.8 ? Activity::kBend : Activity::kWalk;
      goal = CrossingGoal(self);
      a.face = rng_.Uniform(-kPi, kPi);
      a.timer = a.activity == Activity::kBend ? rng_.Uniform(1.0, 2.0) + 2.0 * kTransition : 0.0;
    }
    if (rng_.Bernoulli(0.6)) {
      static constexpr Gesture kGestures[] = {Gesture::kRaiseHand, Gesture::kPoint, Gesture::kWave};
      a.gesture = kGestures[rng_.Index(3)];
    }
    a.path = Route(a.pose.position, goal);
    if (a.path.empty()) {  // nowhere to go: stay a moment and try again
      a.seat.reset();
      a.activity = Activity::kStandBy;
      a.timer = rng_.Uniform(0.5, 1.5);
    }
  }

  // Often across the line of sight to someone else, so that people occlude each other.
  V2 CrossingGoal(size_t self) {
    if (agents_.size() > 1 && rng_.Bernoulli(0.5)) {
      const size_t other =
          (self + 1 + static_cast<size_t>(rng_.Index(static_cast<int>(agents_.size()) - 1))) %
          agents_.size();
      const V2 o = agents_[other].pose.position;
      const double b = std::atan2(o.y(), o.x()) + rng_.Uniform(-0.35, 0.35);
      const V2 p = std::max(1.0, 0.55 * o.norm()) * Dir(b) +
                   1.2 * Dir(b + 0.5 * kPi) * (rng_.Bernoulli(0.5) ? 1 : -1);
      if (fv_.Usable(p, 1.0, 4.5, 0.3) && Clear(p, self, 1.0)) return p;
    }
    return DrawSpot(self);
  }

  void Walk(Agent& a, size_t self) {
    const V2 to = a.path.front() - a.pose.position;
    const double dist = to.norm();
    const double want = std::atan2(to.y(), to.x());
    const double err = WrapAngle(want - a.pose.heading_rad);
    a.pose.heading_rad = WrapAngle(a.pose.heading_rad + std::clamp(err, -3.0 * kDt, 3.0 * kDt));
    const double v = std::abs(err) > Deg(60.0) ? 0.0 : a.speed * std::pow(std::cos(err), 2.0);
    const double moved = std::min(dist, v * kDt);
    const V2 next = a.pose.position + (dist > 1e-9 ? V2(moved * to / dist) : V2::Zero());
    if (moved > 0.0 && !MoveAllowed(a.pose.position, next, self)) {
      a.blocked += kDt;
      a.pose.stride = std::max(0.0, a.pose.stride - 4.0 * kDt);
      if (a.blocked > 1.5) {
        a.blocked = 0.0;
        Choose(a);
      }
      return;
    }
    a.blocked = 0.0;
    a.pose.position = next;
    a.pose.gait_phase = std::fmod(a.pose.gait_phase + moved * PhasePerMetre(), 2.0 * kPi);
    const double target_stride = std::clamp(moved / kDt / 1.2, 0.0, 1.0);
    a.pose.stride += std::clamp(target_stride - a.pose.stride, -4.0 * kDt, 4.0 * kDt);
    if (dist <= 0.03) a.path.erase(a.path.begin());
  }

  double PhasePerMetre() const {
    return kPi / (0.7 * std::clamp(timing_.stature, 0.5, 2.4) / 1.75);
  }

  // At the destination: turn, then sit / stand / bend for a while, with an optional gesture.
  void Stay(Agent& a) {
    a.pose.stride = std::max(0.0, a.pose.stride - 4.0 * kDt);
    const double err = WrapAngle(a.face - a.pose.heading_rad);
    if (std::abs(err) > 0.05 && a.pose.sit == 0.0 && a.pose.bend == 0.0) {
      a.pose.heading_rad = WrapAngle(a.pose.heading_rad + std::clamp(err, -2.5 * kDt, 2.5 * kDt));
      return;
    }
    a.timer -= kDt;
    const double ramp = kDt / kTransition;
    const bool ending = a.timer < kTransition;
    switch (a.activity) {
      case Activity::kSit: {
        // Standing up needs the floor in front of the seat to be free.
        if (ending && a.pose.sit >= 1.0 && !Clear(a.approach, Self(a))) {
          a.timer = kTransition;
          break;
        }
        a.pose.sit = std::clamp(a.pose.sit + (ending ? -ramp : ramp), 0.0, 1.0);
        a.pose.seat_height = a.seat->height;
        a.pose.position = a.approach + a.pose.sit * (a.seat->position - a.approach);
        break;
      }
      case Activity::kBend:
        a.pose.bend =
            std::clamp(a.pose.bend + (ending ? -1.0 : 1.0) * Deg(80.0) * ramp, 0.0, Deg(80.0));
        break;
      case Activity::kStandBy:
      case Activity::kWalk:
        break;
    }
    const bool settled =
        a.activity != Activity::kBend && (a.activity != Activity::kSit || a.pose.sit >= 1.0);
    a.pose.gesture = settled && !ending ? a.gesture : Gesture::kNone;
    if (a.pose.gesture == Gesture::kWave) a.pose.gesture_phase += 2.0 * kPi * 1.5 * kDt;
    if (a.timer <= 0.0 && a.pose.sit == 0.0 && a.pose.bend == 0.0) Choose(a);
  }

  void Step(size_t i) {
    Agent& a = agents_[i];
    if (!a.path.empty()) {
      Walk(a, i);
    } else {
      Stay(a);
    }
  }

  SequenceTiming timing_;
  FloorView fv_;
  const Room& room_;
  Rng& rng_;
  std::vector<Seat> seats_;
  std::vector<Agent> agents_;
};

}  // namespace

std::vector<std::vector<BodyPose>> PlanHomeScene(int persons, const SequenceTiming& timing,
                                                 const View& view, const Room& room, Rng& rng) {
  if (persons <= 0 || timing.frames <= 0)
    return std::vector<std::vector<BodyPose>>(static_cast<size_t>(std::max(persons, 0)));
  HomePlanner planner(persons, timing, view, room, rng);
  return planner.Run();
}

}  // namespace tessera::synth
