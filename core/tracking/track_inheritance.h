#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

namespace tessera::tracking {

// A track's head tops by frame, to compare the tracks of two detector runs on one recording.
struct TrackTrace {
  std::vector<std::pair<int64_t, Eigen::Vector3d>> heads;  // (frame id, head top), any order
};

struct Inheritance {
  std::vector<int> parent;   // per new track: the old track it takes its person from, or -1
  std::vector<size_t> lost;  // old tracks no new track takes over
};

// The rule that keeps a curator's work when detection runs again (docs/detection.md, Re-running
// detection): a new track takes the person of the old track it overlaps most, overlap being the
// number of frames in which the two have head tops within `radius` of each other (ties: the
// earlier old track). A new track overlapping no old track takes nobody's person. Several new
// tracks may take over one old track (the new run split it).
Inheritance InheritTracks(const std::vector<TrackTrace>& old_tracks,
                          const std::vector<TrackTrace>& new_tracks, double radius = 0.3);

}  // namespace tessera::tracking
