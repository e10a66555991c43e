#pragma once

#include <vector>

#include "core/synth/body.h"
#include "core/synth/scene.h"
#include "core/types/camera.h"
#include "core/util/random.h"

namespace tessera::synth {

// The rendered frames of a sequence: `frames` poses, `interval_s` apart (a 15 Hz recording
// subsampled to every 5th frame has interval 5 / 15 s).
struct SequenceTiming {
  int frames = 8;
  double interval_s = 1.0 / 15.0;
  // Of the walker: the step length (0.7 m at 1.75 m, one gait cycle = two steps) scales with it.
  double stature = 1.75;
};

// What the sensor sees of the floor, so that motion stays inside the view.
struct View {
  Intrinsics intrinsics;
  CameraToWorld camera_to_world = CameraToWorld::Identity();
};

// The SRL authors' per-frame positions, which the plans below follow, have their origin this far
// ahead of the sensor along its axis: nearer, a tenth of their walks' frames would lie outside
// the Kinect v2's field of view and a third of their close-ups nearer than it measures
// (docs/accuracy.md, The origin of the authors' positions).
inline constexpr double kSrlOriginAhead = 0.4;  // m

// One person's poses in the SRL sequences (the first seed paper, Sec. IV):
//   1: standing about 2.5 m away, turning clockwise in 45 degree steps (one frame per step);
//   2: a complex walking pattern (straight stretches, turns, stops) across the view;
//   3: walking a loop that covers most of the view frustum, from near the sensor to far;
//   4: close-up interaction: walking in, stepping back, forth and sideways at arm's length,
//      reaching towards the sensor, body cut off at the image border, walking out and in again.
// Walking poses carry a gait phase advancing with the distance walked and arm swing.
std::vector<BodyPose> PlanSrlSequence(int sequence, const SequenceTiming& timing, const View& view,
                                      const Room& room, Rng& rng);

// Several people in a CAD-60-like home scene: sitting on the room's chairs and sofas, bending to
// pick something up, standing next to tall props, walking between them, and gesturing (raised
// hand, pointing, waving), passing in front of each other. Result: [person][frame].
std::vector<std::vector<BodyPose>> PlanHomeScene(int persons, const SequenceTiming& timing,
                                                 const View& view, const Room& room, Rng& rng);

}  // namespace tessera::synth
