#include "core/tracking/track_inheritance.h"

#include <map>

namespace tessera::tracking {
namespace {

int Overlap(const TrackTrace& a, const std::multimap<int64_t, Eigen::Vector3d>& b, double r2) {
  int frames = 0;
  for (const auto& [frame, head] : a.heads) {
    const auto [lo, hi] = b.equal_range(frame);
    for (auto it = lo; it != hi; ++it) {
      if ((it->second - head).squaredNorm() <= r2) {
        ++frames;
        break;
      }
    }
  }
  return frames;
}

}  // namespace

Inheritance InheritTracks(const std::vector<TrackTrace>& old_tracks,
                          const std::vector<TrackTrace>& new_tracks, double radius) {
  std::vector<std::multimap<int64_t, Eigen::Vector3d>> old_by_frame(old_tracks.size());
  for (size_t i = 0; i < old_tracks.size(); ++i)
    for (const auto& [frame, head] : old_tracks[i].heads) old_by_frame[i].emplace(frame, head);
  Inheritance out;
  std::vector<bool> taken(old_tracks.size(), false);
  for (const TrackTrace& track : new_tracks) {
    int best = -1, best_overlap = 0;
    for (size_t i = 0; i < old_tracks.size(); ++i) {
      const int overlap = Overlap(track, old_by_frame[i], radius * radius);
      if (overlap > best_overlap) {
        best_overlap = overlap;
        best = static_cast<int>(i);
      }
    }
    out.parent.push_back(best);
    if (best >= 0) taken[static_cast<size_t>(best)] = true;
  }
  for (size_t i = 0; i < old_tracks.size(); ++i)
    if (!taken[i]) out.lost.push_back(i);
  return out;
}

}  // namespace tessera::tracking
