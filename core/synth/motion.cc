#include "core/synth/motion.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/synth/body_internal.h"

namespace tessera::synth {
namespace {

using internal::Deg;
using internal::Dir;
using internal::FloorView;
using internal::kDt;
using internal::kPi;
using internal::WrapAngle;
using V2 = Eigen::Vector2d;

double FacingSensor(const V2& p) { return std::atan2(-p.y(), -p.x()); }

// The SRL authors' positions and distances (the real figures the plans follow) in the sensor's
// floor frame and back: their origin lies kSrlOriginAhead ahead of the sensor.
V2 FromAuthorsFrame(const V2& p) { return p + V2(kSrlOriginAhead, 0.0); }
double AuthorsDistance(const V2& p) { return (p - V2(kSrlOriginAhead, 0.0)).norm(); }

// Gait phase per metre: one cycle is two steps of 0.7 m at 1.75 m stature.
double PhasePerMetre(const SequenceTiming& t) {
  return kPi / (0.7 * std::clamp(t.stature, 0.5, 2.4) / 1.75);
}

// The SRL authors' walkers slow down near the sensor: the median speed of their per-frame
// velocities in sequences 2 and 3 is 0.47 m/s nearer than 0.8 m, 0.78-0.80 m/s at 0.8-1.2 m and
// 0.95-1.04 m/s from 1.2 to 3.5 m (docs/accuracy.md, Walking speeds). As a share of the walker's
// speed: 0.46 at 0.65 m and nearer, 0.78 at 1.0 m, all of it from 1.4 m on, linear between;
// distances in the authors' frame (AuthorsDistance), as those figures.
double NearSensorSpeedShare(double distance) {
  constexpr std::pair<double, double> kShares[] = {{0.65, 0.46}, {1.0, 0.78}, {1.4, 1.0}};
  if (distance <= kShares[0].first) return kShares[0].second;
  for (size_t i = 1; i < std::size(kShares); ++i) {
    const auto [d0, s0] = kShares[i - 1];
    const auto [d1, s1] = kShares[i];
    if (distance <= d1) return s0 + (s1 - s0) * (distance - d0) / (d1 - d0);
  }
  return 1.0;
}

// The SRL authors' walkers of sequence 2 also slow down at its far end, where they turn and walk
// along the back: median 0.90 m/s at 3.25-3.5 m, 0.71 m/s at 3.5-3.75 m and 0.64 m/s beyond,
// against 1.0-1.1 m/s from 1.5 to 3.0 m (docs/accuracy.md, The walking pattern of sequence 2);
// sequence 3's do not. As a share of the walker's speed: all of it to 3.0 m, 0.68 from 3.6 m on,
// linear between (the authors' frame).
double FarEndSpeedShare(double distance) {
  return 1.0 - 0.32 * std::clamp((distance - 3.0) / 0.6, 0.0, 1.0);
}

// A walker heading for a target: turns on the spot (or, turn_walking, slows down) when the target
// is far off its heading, otherwise walks, slowing in curves; gait phase follows the distance
// walked.
struct Walker {
  BodyPose pose;
  double speed = 1.2;
  double phase_per_metre = kPi / 0.7;
  bool face_sensor = false;       // close-up stepping: the body keeps facing the sensor
  bool slow_near_sensor = false;  // NearSensorSpeedShare
  bool slow_at_far_end = false;   // FarEndSpeedShare
  bool turn_walking = false;      // sharp turns slow the walk to 0.3 of its speed, not to a stop

  // Returns true once at the target.
  bool StepTowards(const V2& target, double dt) {
    const V2 to = target - pose.position;
    const double dist = to.norm();
    double moved = 0.0;
    if (dist > 0.03) {
      const double want = face_sensor ? FacingSensor(pose.position) : std::atan2(to.y(), to.x());
      const double err = WrapAngle(want - pose.heading_rad);
      pose.heading_rad += std::clamp(err, -2.5 * dt, 2.5 * dt);
      const double align = face_sensor ? 1.0 : std::cos(std::min(std::abs(err), Deg(89.0)));
      const double d = AuthorsDistance(pose.position);
      const double near = (slow_near_sensor ? NearSensorSpeedShare(d) : 1.0) *
                          (slow_at_far_end ? FarEndSpeedShare(d) : 1.0);
      const double curve = turn_walking ? std::max(align * align, 0.3)
                           : std::abs(err) > Deg(60.0) && !face_sensor ? 0.0
                                                                       : align * align;
      const double v = near * speed * curve;
      moved = std::min(dist, v * dt);
      pose.position += moved * to / dist;
    }
    pose.gait_phase = std::fmod(pose.gait_phase + moved * phase_per_metre, 2.0 * kPi);
    const double target_stride = std::clamp(moved / dt / 1.2, 0.0, 1.0);
    pose.stride += std::clamp(target_stride - pose.stride, -4.0 * dt, 4.0 * dt);
    return dist <= 0.03;
  }

  void Idle(double dt) { pose.stride = std::max(0.0, pose.stride - 4.0 * dt); }
};

// Standing "at around 2.5m distance" (the first seed paper, Sec. IV): the SRL authors' positions
// of sequence 1 lie 2.04-2.63 m from their origin (10th-90th percentile; docs/accuracy.md, All
// four sequences).
std::vector<BodyPose> Sequence1(const SequenceTiming& t, const FloorView& fv, Rng& rng) {
  V2 p = FromAuthorsFrame(V2(2.36, 0.0));
  for (int i = 0; i < 100; ++i) {
    const double d = rng.Uniform(2.04, 2.63);
    const double b = rng.Uniform(-0.06, 0.06);
    p = FromAuthorsFrame(d * Dir(b));
    if (fv.Free(p, 0.4) && fv.InView(p, 0.4)) break;
  }
  const int step = rng.Index(8);
  const double start = Deg(45.0) * step + Deg(rng.Uniform(-4.0, 4.0));
  std::vector<BodyPose> poses;
  for (int k = 0; k < t.frames; ++k) {
    BodyPose pose;
    const double dy = rng.Uniform(-0.01, 0.01);
    pose.position = p + V2(rng.Uniform(-0.01, 0.01), dy);
    // Turning on the spot re-plants the feet: a little wider or narrower, one foot ahead
    // (estimates; docs/accuracy.md, Stance).
    const double wider = rng.Uniform(-0.03, 0.03);
    pose.stance_change = wider;
    const double ahead = rng.Uniform(-0.06, 0.06);
    pose.stagger = ahead;
    // Clockwise seen from above: the counter-clockwise orientation decreases.
    pose.heading_rad = WrapAngle(FacingSensor(p) + start - Deg(45.0) * k);
    poses.push_back(pose);
  }
  return poses;
}

// The path every SRL subject walked in sequence 2, recovered from the SRL authors' per-frame
// positions (docs/accuracy.md, The walking pattern of sequence 2): the median position at each
// turn over the 137 persons in the authors' frame, x along the sensor's axis and y to its left,
// with the spread over persons (standard deviations from the interquartile ranges).
struct PathTurn {
  double x, y, sd_x, sd_y;
};
constexpr PathTurn kSequence2Path[] = {
    {0.53, -0.02, 0.05, 0.07},  // start, in front of the sensor (not the spread below 0.5 m)
    {3.76, 0.05, 0.21, 0.15},   // straight away from it
    {1.24, 0.64, 0.51, 0.27},   // back, on its left
    {0.60, -0.01, 0.10, 0.19},  // nearest, in front
    {0.77, -0.44, 0.22, 0.27},  // near right
    {3.07, 1.82, 0.24, 0.14},   // far left
    {3.47, 0.03, 0.25, 0.19},   // along the back
    {3.30, -1.67, 0.17, 0.15},  // far right
    {1.65, 1.13, 0.31, 0.26},   // middle left
    {1.42, 0.03, 0.39, 0.27},   // across the middle
    {1.54, -1.16, 0.35, 0.43},  // middle right, where the real recordings end
};

// A person's own turn of the path, drawn around the real one; pulled towards the sensor's axis
// until it lies on the usable floor, as the real walkers go to the view's edge (or a prop).
V2 PlaceTurn(const PathTurn& turn, const FloorView& fv, Rng& rng, double dmin, double dmax,
             double margin) {
  const double y = rng.Normal(turn.y, turn.sd_y);
  const V2 drawn = FromAuthorsFrame(V2(rng.Normal(turn.x, turn.sd_x), y));
  const double d = std::clamp(drawn.norm(), dmin, dmax), b = std::atan2(drawn.y(), drawn.x());
  for (double share = 1.0; share > 0.0; share -= 0.05) {
    const V2 p = d * Dir(b * share);
    if (fv.Usable(p, dmin, dmax, margin)) return p;
  }
  return d * Dir(0.0);
}

// Complex walking (the first seed paper, Sec. IV): the path all the real subjects walked, out
// and back along the line of sight, across in front of the sensor, diagonally to the far left,
// across the back, diagonally to the middle left and across to the right, each turn placed per
// person as the real ones spread; the real recordings take about 25 s for it. Waypoints lie
// from 0.6 m (the sensor's 0.5 m range plus the body's half depth, head and feet cut off there)
// to 4.5 m (the paper's "sensor range between 0.5m and 4.5m"), their centre 0.2 m inside the
// view.
std::vector<BodyPose> Sequence2(const SequenceTiming& t, const FloorView& fv, Rng& rng) {
  const double dmin = 0.6;
  const double dmax = 4.5;
  const double margin = 0.2;
  std::vector<V2> path;
  for (const PathTurn& turn : kSequence2Path) {
    const V2 p = PlaceTurn(turn, fv, rng, dmin, dmax, margin);
    // A turn the straight walk cannot reach past a prop is left out.
    if (path.empty() || fv.SegmentUsable(path.back(), p, dmin, dmax, margin)) path.push_back(p);
  }
  // Recordings longer than the real ones walk the path again from its start, or back along it
  // when the way from its end to its start is blocked.
  const bool again = fv.SegmentUsable(path.back(), path.front(), dmin, dmax, margin);
  size_t next = path.size() > 1 ? 1 : 0;
  bool back = false;
  Walker w;
  w.speed = rng.Uniform(0.9, 1.2);  // as sequence 3's: the real walks' median 0.95-1.1 m/s
  w.slow_near_sensor = true;
  w.slow_at_far_end = true;
  // The real walkers seldom stop (2-3% of their frames from 1.2 to 3.5 m slower than 0.3 m/s) and
  // walk the path's 19.5 m in about 25 s.
  w.turn_walking = true;
  w.phase_per_metre = PhasePerMetre(t);
  w.pose.position = path[0];
  const V2 out = path[next] - path[0];
  w.pose.heading_rad = std::atan2(out.y(), out.x()) + Deg(rng.Uniform(-20.0, 20.0));
  w.pose.gait_phase = rng.Uniform(0.0, 2.0 * kPi);
  // The real recordings start with the person standing: 56% of their first 9 frames (0.6 s) are
  // slower than 0.3 m/s.
  double pause = rng.Uniform(0.0, 0.6);
  std::vector<BodyPose> poses;
  double next_frame = 0.0;
  for (double time = 0.0; static_cast<int>(poses.size()) < t.frames; time += kDt) {
    while (static_cast<int>(poses.size()) < t.frames && next_frame <= time + 1e-9) {
      poses.push_back(w.pose);
      next_frame += t.interval_s;
    }
    if (pause > 0.0) {
      pause -= kDt;
      w.Idle(kDt);
      continue;
    }
    if (w.StepTowards(path[next], kDt) && path.size() > 1) {
      if (next == path.size() - 1 && again) {
        next = 0;
      } else {
        if (next == 0 || next == path.size() - 1) back = next != 0;
        next = back ? next - 1 : next + 1;
      }
    }
  }
  return poses;
}

// A loop that "covers almost the entire view frustum" (the first seed paper, Sec. IV). The SRL
// authors' per-frame positions of this sequence (docs/accuracy.md, Walking distances) take each
// person from 0.53-0.84 m to 3.49-3.98 m from their origin (5th-95th percentiles over persons),
// while the loop's sides stay near the edges of the view: a circle through both ends would leave
// the view by 10 degrees on each side, so the loop is an ellipse along the line of sight whose
// sides touch the view's edges, a person's centre 0.1 m inside them.
std::vector<BodyPose> Sequence3(const SequenceTiming& t, const FloorView& fv, Rng& rng) {
  const double half_fov = std::min(fv.LeftBearing(), -fv.RightBearing());
  double centre = 2.2, along = 1.5, across = 1.0;
  const auto at = [&](double a) { return V2(centre + along * std::cos(a), across * std::sin(a)); };
  // A prop at the view's edge narrows the loop, as it would a real walker's.
  bool ok = false;
  for (double share = 1.0; share > 0.65 && !ok; share -= 0.1) {
    for (int attempt = 0; attempt < 100 && !ok; ++attempt) {
      const double near = kSrlOriginAhead + rng.Uniform(0.53, 0.84);
      const double far = kSrlOriginAhead + rng.Uniform(3.49, 3.98);
      centre = 0.5 * (near + far);
      along = 0.5 * (far - near);
      // The tangents from the sensor touch the ellipse sqrt(centre^2 - along^2) away.
      const double touch = std::sqrt(centre * centre - along * along);
      across = share * std::tan(half_fov - std::atan2(0.1, touch)) * touch;
      ok = true;
      for (int i = 0; i < 72 && ok; ++i) {
        ok = fv.Free(at(i * kPi / 36.0), 0.35) && fv.InView(at(i * kPi / 36.0), 0.05);
      }
    }
  }
  const double speed = rng.Uniform(0.9, 1.2);
  const double direction = rng.Bernoulli(0.5) ? 1.0 : -1.0;
  double angle = rng.Uniform(0.0, 2.0 * kPi);
  double phase = rng.Uniform(0.0, 2.0 * kPi);
  std::vector<BodyPose> poses;
  for (int k = 0; k < t.frames; ++k) {
    const V2 tangent = direction * V2(-along * std::sin(angle), across * std::cos(angle));
    BodyPose pose;
    pose.position = at(angle);
    pose.heading_rad = std::atan2(tangent.y(), tangent.x());
    pose.stride = NearSensorSpeedShare(AuthorsDistance(pose.position));  // shorter when slower
    pose.gait_phase = phase;
    poses.push_back(pose);
    // Small steps of the angle by the local arc length, at the walking speed slowed near the
    // sensor; the gait follows the distance walked.
    double walked = 0.0;
    for (double time = 0.0; time < t.interval_s - 1e-12; time += kDt) {
      const double dt = std::min(kDt, t.interval_s - time);
      const double step = dt * speed * NearSensorSpeedShare(AuthorsDistance(at(angle)));
      const double rate = std::hypot(along * std::sin(angle), across * std::cos(angle));
      angle += direction * step / std::max(rate, 1e-6);
      walked += step;
    }
    phase = std::fmod(phase + walked * PhasePerMetre(t), 2.0 * kPi);
  }
  return poses;
}

// At arm's length from the sensor: small steps back, forth and sideways while facing it, pausing
// to reach towards it. The SRL authors' close-up frames lie 0.53 m (5th percentile) to about
// 1.0 m from the sensor, 71% of those nearer than 0.8 m nearly still (docs/accuracy.md, Sequence
// 4's walk).
struct CloseUp {
  static constexpr double kNear = 0.55, kReach = 1.0, kMargin = 0.12;
  double speed = 0.45;
  bool right_handed = true;
  V2 target = V2::Zero();
  double pause = 0.0;

  // One time step of the walker `w`; `time` drives the heading's sway.
  void Step(Walker& w, const FloorView& fv, Rng& rng, double time) {
    w.face_sensor = true;
    w.turn_walking = false;
    w.speed = speed;
    if (pause > 0.0) {
      pause -= kDt;
      w.Idle(kDt);
      if (pause <= 0.0) w.pose.gesture = Gesture::kNone;
    } else if (w.StepTowards(target, kDt)) {
      pause = rng.Uniform(0.3, 1.5);
      if (rng.Bernoulli(0.4)) {
        w.pose.gesture = Gesture::kPoint;
        w.pose.gesture_right = right_handed;
        pause += 1.0;
      }
      const V2 c = fv.Draw(rng, kNear, kReach, kMargin, w.pose.position);
      // Steps, not walks: at most 0.6 m at a time.
      const V2 step = c - w.pose.position;
      target = w.pose.position + step * std::min(1.0, 0.6 / std::max(step.norm(), 1e-6));
      if (!fv.Usable(target, kNear, kReach, kMargin)) target = w.pose.position;
    }
    // People do not face the sensor exactly: a sway of 8 degrees, turned to at walking pace.
    const double want = FacingSensor(w.pose.position) + Deg(8.0) * std::sin(0.7 * time);
    const double err = WrapAngle(want - w.pose.heading_rad);
    w.pose.heading_rad += std::clamp(err, -2.5 * kDt, 2.5 * kDt);
  }
};

// Close-up interaction (the first seed paper, Sec. IV: the subject "steps back, forth and
// sideways in front of the sensor as if he/she is physically interacting with the robot's touch
// screen or manipulator"), in the order the SRL authors' per-frame positions show it
// (docs/accuracy.md, Sequence 4's walk): walk in from 2.3-3.3 m, interact, turn round and walk out
// to 1.9-3.6 m, turn and walk in again, interact until the recording ends.
std::vector<BodyPose> Sequence4(const SequenceTiming& t, const FloorView& fv, Rng& rng) {
  enum class Leg { kIn, kClose, kOut, kFar, kBack, kCloseToEnd };
  Walker w;
  w.phase_per_metre = PhasePerMetre(t);
  w.slow_near_sensor = true;
  const double walk_speed = rng.Uniform(0.8, 1.1);
  CloseUp close;
  close.speed = rng.Uniform(0.35, 0.6);
  close.right_handed = rng.Bernoulli(0.8);
  w.pose.position = fv.Draw(rng, 2.3, 3.3, 0.2, FromAuthorsFrame(V2(2.45, 0.0)));
  w.pose.heading_rad = FacingSensor(w.pose.position) + Deg(rng.Uniform(-20.0, 20.0));
  w.pose.gait_phase = rng.Uniform(0.0, 2.0 * kPi);
  close.target = fv.Draw(rng, CloseUp::kNear, CloseUp::kReach, CloseUp::kMargin, V2(0.8, 0.0));
  // The real first visits last 0.8-4.0 s, half of them less than 1.7 s, the turn to leave (about
  // a second here) included.
  double first_visit = std::exp(rng.Uniform(std::log(0.3), std::log(3.0)));
  const V2 away = fv.Draw(rng, 1.9, 3.6, 0.2, w.pose.position);
  double far_pause = rng.Uniform(0.0, 0.6);
  Leg leg = Leg::kIn;
  std::vector<BodyPose> poses;
  double next_frame = 0.0;
  for (double time = 0.0; static_cast<int>(poses.size()) < t.frames; time += kDt) {
    const bool closing = leg == Leg::kClose || leg == Leg::kCloseToEnd;
    while (static_cast<int>(poses.size()) < t.frames && next_frame <= time + 1e-9) {
      BodyPose p = w.pose;
      if (closing) p.stride = std::min(p.stride, 0.45);
      poses.push_back(p);
      next_frame += t.interval_s;
    }
    if (closing) {
      close.Step(w, fv, rng, time);
      first_visit -= kDt;
      if (leg == Leg::kClose && first_visit <= 0.0) {
        leg = Leg::kOut;  // leaving ends a pause or a gesture
        close.pause = 0.0;
        w.pose.gesture = Gesture::kNone;
      }
      continue;
    }
    if (leg == Leg::kFar) {
      far_pause -= kDt;
      w.Idle(kDt);
      if (far_pause <= 0.0) leg = Leg::kBack;
      continue;
    }
    // Walking in or out: turning while walking, as at sequence 2's turns.
    w.face_sensor = false;
    w.turn_walking = true;
    w.speed = walk_speed;
    if (w.StepTowards(leg == Leg::kOut ? away : close.target, kDt)) {
      leg = leg == Leg::kIn ? Leg::kClose : leg == Leg::kOut ? Leg::kFar : Leg::kCloseToEnd;
    }
  }
  return poses;
}

}  // namespace

std::vector<BodyPose> PlanSrlSequence(int sequence, const SequenceTiming& timing, const View& view,
                                      const Room& room, Rng& rng) {
  const FloorView fv(view, room);
  switch (sequence) {
    case 1:
      return Sequence1(timing, fv, rng);
    case 2:
      return Sequence2(timing, fv, rng);
    case 3:
      return Sequence3(timing, fv, rng);
    case 4:
      return Sequence4(timing, fv, rng);
    default:
      throw std::invalid_argument("SRL sequences are numbered 1 to 4, not " +
                                  std::to_string(sequence));
  }
}

}  // namespace tessera::synth
