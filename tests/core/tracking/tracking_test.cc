// Tracks: the assignment solver, the Kalman linker's birth and death rules, and the rule that
// keeps a curator's person assignments when detection runs again.
#include <gtest/gtest.h>

#include "core/tracking/hungarian.h"
#include "core/tracking/track_inheritance.h"
#include "core/tracking/track_linker.h"

namespace tessera::tracking {
namespace {

TEST(SolveAssignment, FindsTheCheapestPairing) {
  // Greedy would take (0,0) = 1 and pay 10 for (1,1); the optimum is 2 + 3.
  EXPECT_EQ(SolveAssignment({1, 2, 3, 10}, 2, 2), (std::vector<int>{1, 0}));
  // More rows than columns: one row stays unassigned.
  EXPECT_EQ(SolveAssignment({5, 1, 2}, 3, 1), (std::vector<int>{-1, 0, -1}));
  EXPECT_EQ(SolveAssignment({4, 1, 3, 2, 0, 5, 3, 2, 2}, 3, 3), (std::vector<int>{1, 0, 2}));
  EXPECT_TRUE(SolveAssignment({}, 0, 3).empty());
}

std::vector<FrameDetections> Walk(
    int frames, double dt, const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& people) {
  std::vector<FrameDetections> out;
  for (int f = 0; f < frames; ++f) {
    FrameDetections d;
    d.timestamp = f * dt;
    for (const auto& [start, velocity] : people) d.positions.push_back(start + f * dt * velocity);
    out.push_back(d);
  }
  return out;
}

TEST(LinkTracks, KeepsTwoWalkersApartAsTheyCross) {
  // Two people walking towards each other across the view, 0.6 m apart in x.
  const auto frames = Walk(30, 0.2, {{{3.0, -1.5}, {0.0, 1.0}}, {{3.6, 1.5}, {0.0, -1.0}}});
  const TrackingResult r = LinkTracks(frames, {});
  EXPECT_EQ(r.tracks, 2);
  for (size_t f = 0; f < frames.size(); ++f) {
    EXPECT_EQ(r.track_of[f][0], r.track_of[0][0]) << "frame " << f;
    EXPECT_EQ(r.track_of[f][1], r.track_of[0][1]) << "frame " << f;
  }
  EXPECT_NE(r.track_of[0][0], r.track_of[0][1]);
}

TEST(LinkTracks, ASingleFalseDetectionBecomesNoTrack) {
  auto frames = Walk(10, 0.2, {{{2.0, 0.0}, {0.5, 0.0}}});
  frames[4].positions.push_back({4.0, 2.0});
  const TrackingResult r = LinkTracks(frames, {});
  EXPECT_EQ(r.tracks, 1);
  EXPECT_EQ(r.track_of[4][1], -1);
}

TEST(LinkTracks, BridgesAShortGapAndEndsAfterALongOne) {
  TrackerOptions o;
  o.max_missed = 3;
  auto frames = Walk(20, 0.1, {{{2.0, 0.0}, {0.0, 0.5}}});
  for (int f : {5, 6}) frames[static_cast<size_t>(f)].positions.clear();  // missed twice: bridged
  for (int f = 10; f < 15; ++f)
    frames[static_cast<size_t>(f)].positions.clear();  // five times: ends
  const TrackingResult r = LinkTracks(frames, o);
  EXPECT_EQ(r.track_of[4][0], r.track_of[7][0]);
  EXPECT_NE(r.track_of[9][0], r.track_of[15][0]);
  EXPECT_EQ(r.tracks, 2);
}

TEST(InheritTracks, ANewTrackTakesThePersonOfTheOldOneItOverlapsMost) {
  auto trace = [](int first, int last, double y) {
    TrackTrace t;
    for (int f = first; f <= last; ++f) t.heads.emplace_back(f, Eigen::Vector3d(3.0, y, 1.7));
    return t;
  };
  const std::vector<TrackTrace> old_tracks = {trace(0, 9, 0.0), trace(0, 9, 1.0),
                                              trace(20, 25, 0.0)};
  // New: one follows the first old track for 8 frames and the second for 2 (an identity switch),
  // one the second, one is in frames no old track had.
  TrackTrace mixed = trace(0, 7, 0.02);
  for (int f = 8; f <= 9; ++f) mixed.heads.emplace_back(f, Eigen::Vector3d(3.0, 1.0, 1.7));
  const Inheritance r = InheritTracks(old_tracks, {mixed, trace(0, 9, 0.98), trace(40, 45, 0.0)});
  EXPECT_EQ(r.parent, (std::vector<int>{0, 1, -1}));
  EXPECT_EQ(r.lost, (std::vector<size_t>{2}));  // frames 20-25 are nobody's now
}

}  // namespace
}  // namespace tessera::tracking
